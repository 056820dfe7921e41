"""The batch spec file: factors, a design, skip rules and clips, read through ``configfile``.

::

    [batch]
    design = "grid"              # grid (every combination) | list ([[item]] tables) | random
    samples = 1000               # random: how many items
    seed = 1                     # every random draw comes from it
    latin_hypercube = false      # random: stratify each drawn factor (scipy.stats.qmc)

    [factors]
    "au:AU12" = { range = [0.0, 1.0], step = 0.1 }   # 0, 0.1, ... 1 (both ends included)
    view = ["front", "three-quarter"]                 # a list of values
    size = "256x256"                                  # one value: every item has it
    background = "transparent"                        # RGBA PNGs (or "studio", "#00ff00")
    gaze_x = { uniform = [-0.5, 0.5], draws = 3 }     # three seeded draws (grid, list)
    "au:AU6" = { uniform = [0.0, 1.0] }               # random design: drawn for every sample

    [[skip]]                     # items matching every condition of one rule are left out
    view = "side"
    "au:AU12" = { above = 0.5 }  # also below, at_least, at_most; a list means "one of"

    [clip]                       # every item becomes an onset-apex-offset ramp of frames
    onset = 4
    apex = 2
    offset = 4
    video = true                 # and one H.264 video per item, made from them (fps = 30)

Every mistake is one ``FILE:LINE:COL: key: problem`` line (``ConfigError``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from puppeteer import configfile
from puppeteer.batch import factors as known
from puppeteer.configfile import Table
from puppeteer.errors import UserError

DESIGNS = ("grid", "list", "random")
MAX_ITEMS = 10_000_000
MAX_VALUES = 100_000
SKIP_TESTS = ("above", "below", "at_least", "at_most")


@dataclass(frozen=True)
class Factor:
    """One factor: discrete ``values``, or a continuous ``uniform`` (low, high) range of which a
    grid or list design takes ``draws`` seeded values and a random design draws per sample."""

    name: str
    values: tuple = ()
    uniform: tuple[float, float] | None = None
    draws: int = 0


@dataclass(frozen=True)
class Condition:
    """``name`` equal to one of ``values`` (test "in") or compared with ``values[0]``."""

    name: str
    test: str
    values: tuple


@dataclass(frozen=True)
class Clip:
    """Frame counts of a clip's ramp: rising from neutral, holding the item, falling back."""

    onset: int
    apex: int
    offset: int
    video: bool = False         # also one H.264 video per item, made from its frames
    fps: float = 30.0

    @property
    def frames(self) -> int:
        return self.onset + self.apex + self.offset

    def ramp(self) -> list[float]:
        """The level scale of each frame: 0 .. <1 over the onset, 1 at the apex, <1 .. 0 after."""
        up = [i / self.onset for i in range(self.onset)]
        down = [1.0 - (i + 1) / self.offset for i in range(self.offset)]
        return up + [1.0] * self.apex + down


@dataclass(frozen=True)
class BatchSpec:
    path: Path
    design: str
    seed: int
    samples: int
    latin_hypercube: bool
    factors: tuple[Factor, ...]
    items: tuple[dict, ...]
    skips: tuple[tuple[Condition, ...], ...]
    clip: Clip | None

    @property
    def base(self) -> Path:
        """The folder relative paths in the spec (``face``) are read from."""
        return self.path.parent


def read_spec(path: Path | str) -> BatchSpec:
    """Read and check a spec file; ConfigError (one line at the key) for every mistake."""
    doc = configfile.read(path, "batch spec", empty_hint="it needs a [factors] table (docs/batch.md)")
    root = doc.root
    root.check_keys(("batch", "factors", "item", "skip", "clip"), kind="table")
    batch = root.table("batch", {})
    batch.check_keys(("design", "seed", "samples", "latin_hypercube"))
    design = batch.string("design", "grid", choices=DESIGNS, kind="design")
    seed = batch.integer("seed", 0, 2**63 - 1, default=0)
    samples = batch.integer("samples", 1, MAX_ITEMS, default=0)
    if design == "random" and "samples" not in batch:
        raise batch.doc.error(batch.keypath, "missing key 'samples' in [batch] (a random design "
                                             "draws that many items)", named=False)
    if design != "random":
        for key in ("samples", "latin_hypercube"):
            if key in batch:
                raise batch.error(key, f"only for design = \"random\" (this one is {design!r})")
    lhs = batch.boolean("latin_hypercube", False)
    table = root.table("factors", {})
    factors = tuple(_factor(table, name, design) for name in table)
    items = tuple(_item(t) for t in root.array("item"))
    if design == "list" and not items:
        raise root.doc.error((), "design = \"list\" needs [[item]] tables, one per item", named=False)
    if design != "list" and items:
        raise root.error("item", f"[[item]] tables are for design = \"list\" (this one is {design!r})")
    if design == "list":
        for f in factors:
            if len(f.values) > 1 or f.draws > 1:
                raise table.error(f.name, "in a list design [factors] holds one value shared by every "
                                          "item; give the items their own values in [[item]]")
    skips = tuple(_skip(t) for t in root.array("skip"))
    clip = _clip(root.table("clip"), factors) if "clip" in root else None
    return BatchSpec(doc.path, design, seed, samples, lhs, factors, items, skips, clip)


def _checked(table: Table, key, name: str, value):
    try:
        return known.check_value(name, value)
    except UserError as exc:
        raise table.error(key, str(exc)) from None


def _kind(table: Table, name: str) -> known.Kind:
    try:
        return known.kind_of(name)
    except UserError as exc:
        raise table.doc.error(table.keypath + (name,), str(exc), named=False) from None


def _factor(table: Table, name: str, design: str) -> Factor:
    kind = _kind(table, name)
    raw = table.raw(name)
    if isinstance(raw, list):
        if not raw:
            raise table.error(name, "an empty list of values: give at least one")
        if len(raw) > MAX_VALUES:
            raise table.error(name, f"more than {MAX_VALUES} values")
        values = tuple(_checked(table, name, name, v) for v in raw)
        if len(set(values)) != len(values):
            raise table.error(name, "a value is listed twice (items would repeat)")
        return Factor(name, values)
    if not isinstance(raw, dict):
        return Factor(name, (_checked(table, name, name, raw),))
    sub = table.table(name)
    forms = [k for k in ("values", "range", "uniform") if k in sub]
    if len(forms) != 1:
        raise table.error(name, "give exactly one of values = [...], range = [low, high] with step, "
                                "or uniform = [low, high]")
    if forms == ["values"]:
        sub.check_keys(("values",))
        return _factor_values(table, name, sub.raw("values"))
    if kind.kind != "number":
        raise sub.error(forms[0], f"{name} takes {', '.join(map(str, kind.choices or ()))} "
                                  f"or strings, not a numeric {forms[0]}; use values = [...]")
    if forms == ["range"]:
        sub.check_keys(("range", "step"), required=("range", "step"))
        low, high = sub.numbers("range", 2, kind.low, kind.high)
        step = sub.number("step", above=0.0)
        if high < low:
            raise sub.error("range", f"range [{low:g}, {high:g}] runs backwards")
        count = math.floor((high - low) / step + 1e-9) + 1     # high when a step lands on it
        if count > MAX_VALUES:
            raise sub.error("step", f"{count} values; at most {MAX_VALUES}")
        values = tuple(round(min(low + i * step, high), 12) for i in range(count))
        return Factor(name, values)
    sub.check_keys(("uniform", "draws"))
    low, high = sub.numbers("uniform", 2, kind.low, kind.high)
    if high <= low:
        raise sub.error("uniform", f"uniform [{low:g}, {high:g}] is empty; low must be below high")
    draws = sub.integer("draws", 1, MAX_VALUES, default=0)
    if design == "random" and draws:
        raise sub.error("draws", "a random design draws a value for every sample; leave draws out")
    if design != "random" and not draws:
        raise table.doc.error(sub.keypath, f"missing key 'draws' in [factors.{name}] (a {design} "
                                           f"design takes that many seeded values from the range)",
                              named=False)
    return Factor(name, (), (low, high), draws)


def _factor_values(table: Table, name: str, raw) -> Factor:
    if not isinstance(raw, list) or not raw:
        raise table.error(name, "values must be a list of at least one value")
    values = tuple(_checked(table, name, name, v) for v in raw)
    if len(set(values)) != len(values):
        raise table.error(name, "a value is listed twice (items would repeat)")
    return Factor(name, values)


def _item(table: Table) -> dict:
    out = {}
    for name in table:
        _kind(table, name)
        value = table.raw(name)
        if isinstance(value, (list, dict)):
            raise table.error(name, "an [[item]] gives one value per factor")
        out[name] = _checked(table, name, name, value)
    if not out:
        raise table.doc.error(table.keypath, "an empty [[item]]: give it at least one factor", named=False)
    return out


def _skip(table: Table) -> tuple[Condition, ...]:
    conditions = []
    for name in table:
        kind = _kind(table, name)
        raw = table.raw(name)
        if isinstance(raw, dict):
            sub = table.table(name)
            sub.check_keys(SKIP_TESTS, kind="test")
            if kind.kind != "number":
                raise table.error(name, f"{', '.join(SKIP_TESTS)} compare numbers; {name} is not one")
            for test in sub:
                conditions.append(Condition(name, test, (sub.number(test),)))
        elif isinstance(raw, list):
            conditions.append(Condition(name, "in", tuple(_checked(table, name, name, v) for v in raw)))
        else:
            conditions.append(Condition(name, "in", (_checked(table, name, name, raw),)))
    if not conditions:
        raise table.doc.error(table.keypath, "an empty [[skip]] would skip every item", named=False)
    return tuple(conditions)


def _clip(table: Table, factors: tuple[Factor, ...]) -> Clip:
    table.check_keys(("onset", "apex", "offset", "video", "fps"), required=("onset", "apex", "offset"))
    clip = Clip(table.integer("onset", 1, 1000), table.integer("apex", 0, 1000), table.integer("offset", 1, 1000),
                table.boolean("video", False), table.number("fps", 1.0, 240.0, default=30.0))
    if clip.video:
        sizes = next((f.values for f in factors if f.name == "size"), (known.DEFAULTS["size"],))
        for size in sizes:
            width, height = (int(v) for v in size.lower().split("x"))
            if width % 2 or height % 2:
                raise table.error("video", f"H.264 needs even image sides; size {size!r} has an odd one")
    return clip
