"""The names a performer can drive, and the face state that holds their levels.

Everything that moves the face is a *control* with a level: the vector muscles of
``configs/face/muscles.toml`` and the other controls of ``configs/face/controls.toml`` (jaw, gaze,
lids, mouth, blink). Expressions (``configs/expressions.toml``) and FACS action units
(``configs/action_units.toml``) are intensities that the expression layer turns into control
levels. Inputs, playback and the CLI write into a FaceState by name; the solver reads its levels.
Keeping the vocabulary in one place is what lets a mapping file be checked before it is used.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from puppeteer import resources
from puppeteer.errors import UserError, unknown_name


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


def _load_toml(path: Path) -> dict:
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: {exc}") from None


@cache
def default_space() -> ControlSpace:
    """The control space of the default rig, read from configs/."""
    return load_space(resources.folder("configs"))


def load_space(configs: Path) -> ControlSpace:
    """Build the control space from a configs folder."""
    muscles = _load_toml(configs / "face" / "muscles.toml")
    others = _load_toml(configs / "face" / "controls.toml")
    controls = [Control(name, "vector", doc=m.get("doc", "")) for name, m in muscles["muscle"].items()]
    for name, c in others["control"].items():
        controls.append(Control(name, c["kind"], c.get("low", 0.0), c.get("high", 1.0),
                                c.get("rest", 0.0), c.get("doc", "")))
    expr_path = configs / "expressions.toml"
    au_path = configs / "action_units.toml"
    expressions = tuple(_load_toml(expr_path).get("emotion", {})) if expr_path.exists() else ()
    aus = tuple(_load_toml(au_path).get("au", {})) if au_path.exists() else ()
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
