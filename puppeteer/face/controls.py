"""The names a performer can drive, and the face state that holds their levels.

Everything that moves the face is a *control* with a level: the vector muscles of
``configs/face/muscles.toml`` and the other controls of ``configs/face/controls.toml`` (jaw, gaze,
lids, mouth, blink). Expressions (``configs/expressions.toml``) and FACS action units
(``configs/action_units.toml``) are intensities that the expression layer turns into control
levels. Inputs, playback and the CLI write into a FaceState by name; the solver reads its levels.
Keeping the vocabulary in one place is what lets a mapping file be checked before it is used.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from puppeteer import configfile, resources
from puppeteer.errors import unknown_name


@dataclass(frozen=True)
class Control:
    """One face control: its name, what kind of thing it drives, its valid range and rest value."""

    name: str
    kind: str
    low: float = 0.0
    high: float = 1.0
    rest: float = 0.0
    doc: str = ""


@dataclass(frozen=True)
class ControlSpace:
    """The vocabulary of one face rig: controls, expressions and action units by name."""

    controls: tuple[Control, ...]
    expressions: tuple[str, ...] = ()
    action_units: tuple[str, ...] = ()
    index: dict[str, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "index", {c.name: i for i, c in enumerate(self.controls)})
        if len(self.index) != len(self.controls):
            raise ValueError("duplicate control names")

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.controls]

    def control(self, name: str) -> Control:
        try:
            return self.controls[self.index[name]]
        except KeyError:
            raise unknown_name("face control", name, self.index) from None

    def sides(self, name: str) -> tuple[str, ...]:
        """The controls a rule name stands for: itself, or both ``<name>_right`` and ``<name>_left``.

        Expression and action-unit rules name a paired muscle once ("zygomatic_major") and mean
        both sides; a sided name ("orbicularis_oculi_palpebralis_right") means that side only.
        Empty when the name is neither.
        """
        if name in self.index:
            return (name,)
        pair = (f"{name}_right", f"{name}_left")
        return pair if all(p in self.index for p in pair) else ()

    def targets(self) -> list[str]:
        """Every addressable target: controls, ``expression:<name>`` and ``au:<AUn>``."""
        return (self.names + [f"expression:{e}" for e in self.expressions]
                + [f"au:{a}" for a in self.action_units])

    def check_target(self, target: str) -> str:
        """Validate a target name as written in a mapping or on the command line."""
        kind, _, name = target.partition(":")
        if name and kind == "expression":
            if name not in self.expressions:
                raise unknown_name("expression", name, self.expressions)
        elif name and kind == "au":
            if name not in self.action_units:
                raise unknown_name("action unit", name, self.action_units)
        elif target not in self.index:
            raise unknown_name("face control", target, self.targets())
        return target


CONTROL_KEYS = ("kind", "low", "high", "rest", "doc")


def load_controls(path: Path) -> tuple[Control, ...]:
    """The [control.<name>] tables of a controls.toml (the controls that are not vector muscles)."""
    doc = configfile.read(path, "controls file", "it needs [control.<name>] tables")
    doc.root.check_keys(("control",), required=("control",), kind="table")
    out = []
    for name, c in doc.root.table("control").tables():
        c.check_keys(CONTROL_KEYS, required=("kind",))
        low, high = c.number("low", default=0.0), c.number("high", default=1.0)
        if not low < high:
            raise c.error("high", f"high {high:g} must be above low {low:g}")
        out.append(Control(name, c.string("kind"), low, high, c.number("rest", low, high, default=0.0),
                           c.string("doc", "")))
    return tuple(out)


def _names(path: Path, table: str) -> tuple[str, ...]:
    """The names of the [<table>.<name>] tables of a file (expressions, action units), if it exists."""
    if not path.exists():
        return ()
    return tuple(name for name, _ in configfile.read(path).root.table(table, {}).tables())


@cache
def default_space() -> ControlSpace:
    """The control space of the default rig, read from configs/."""
    return load_space(resources.folder("configs"))


def load_space(configs: Path) -> ControlSpace:
    """Build the control space from a configs folder."""
    from puppeteer.face.muscles import load_muscles  # noqa: PLC0415 - the muscle file only when a control space is loaded
    muscles = load_muscles(configs / "face" / "muscles.toml")
    controls = [Control(name, "vector", doc=doc) for name, doc in zip(muscles.names, muscles.doc)]
    controls += load_controls(configs / "face" / "controls.toml")
    names = {c.name for c in controls}
    if len(names) != len(controls):
        dup = next(c.name for c in controls if sum(d.name == c.name for d in controls) > 1)
        raise configfile.ConfigError(configs / "face" / "controls.toml", f"control {dup!r} is also a muscle")
    expressions = _names(configs / "expressions.toml", "emotion")
    aus = _names(configs / "action_units.toml", "au")
    return ControlSpace(tuple(controls), expressions, aus)


class FaceState:
    """Levels of every control plus expression and action-unit intensities.

    The state is plain data: the solver is a pure function of it, so the same state always gives
    the same face. ``levels`` is a float64 array in the order of ``space.controls``.
    """

    def __init__(self, space: ControlSpace | None = None) -> None:
        self.space = space or default_space()
        self.levels = np.array([c.rest for c in self.space.controls], dtype=np.float64)
        self.expressions: dict[str, float] = {}
        self.action_units: dict[str, float] = {}

    def set(self, target: str, value: float) -> None:
        """Set a control, ``expression:<name>`` or ``au:<AUn>`` to ``value`` (clipped to range)."""
        kind, _, name = target.partition(":")
        if name and kind == "expression":
            self.space.check_target(target)
            self.expressions[name] = float(min(1.0, max(0.0, value)))
        elif name and kind == "au":
            self.space.check_target(target)
            self.action_units[name] = float(min(1.0, max(0.0, value)))
        else:
            c = self.space.control(target)
            self.levels[self.space.index[target]] = min(c.high, max(c.low, float(value)))

    def get(self, target: str) -> float:
        kind, _, name = target.partition(":")
        if name and kind == "expression":
            self.space.check_target(target)
            return self.expressions.get(name, 0.0)
        if name and kind == "au":
            self.space.check_target(target)
            return self.action_units.get(name, 0.0)
        self.space.control(target)
        return float(self.levels[self.space.index[target]])

    def neutral(self) -> None:
        """Return every control to rest and clear expressions and action units."""
        self.levels[:] = [c.rest for c in self.space.controls]
        self.expressions.clear()
        self.action_units.clear()

    def copy(self) -> "FaceState":
        other = FaceState(self.space)
        other.levels = self.levels.copy()
        other.expressions = dict(self.expressions)
        other.action_units = dict(self.action_units)
        return other

    def as_dict(self) -> dict[str, float]:
        """Every non-rest value by target name (for takes, exports and logs)."""
        out = {c.name: float(v) for c, v in zip(self.space.controls, self.levels) if v != c.rest}
        out.update({f"expression:{k}": v for k, v in self.expressions.items() if v})
        out.update({f"au:{k}": v for k, v in self.action_units.items() if v})
        return out
