"""What a factor may be called and which values it may take.

A factor is either a *setting* of the picture (view, iris colour, face, size, anti-aliasing,
background, the solver's scheme) or a *face target* of the control space: a control (``zygomatic_major_right``,
``gaze_x``, ``head_yaw``), an action unit (``au:AU12``) or an expression (``expression:happiness``)
with its level. ``expression`` and ``au`` as plain names are categorical factors whose level is
the ``intensity`` factor, so an emotion x intensity grid is two factors, not one per emotion.

Every value is checked here when the spec is read, so a worker never meets a bad one.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from puppeteer.errors import UserError, unknown_name
from puppeteer.face.controls import ControlSpace, default_space
from puppeteer.face.solver import COMBINE, DEFAULT_DC

ANTIALIAS = ("msaa", "fxaa", "none")
LODS = (0, 1, 2)
NEUTRAL = "neutral"             # the value of ``expression`` / ``au`` that sets nothing
POSE_TARGETS = ("gaze_x", "gaze_y", "head_yaw", "head_pitch", "head_roll")   # not ramped by clips

# settings every item has, with their defaults (a spec changes them as factors)
DEFAULTS: dict[str, object] = {
    "face": "default", "lod": 0, "view": "front", "size": "256x256", "antialias": "msaa",
    "iris": None, "combine": "parallel", "dc": DEFAULT_DC, "wrinkles": True, "background": "studio",
}
CATEGORICAL = ("expression", "au")
SETTINGS = tuple(DEFAULTS) + CATEGORICAL + ("intensity",)


@dataclass(frozen=True)
class Kind:
    """The values a factor takes: ``number`` in [low, high], ``text`` among ``choices`` (None: any
    string, checked by ``check``), ``integer`` among ``choices`` or ``boolean``."""

    kind: str
    low: float = 0.0
    high: float = 1.0
    choices: tuple | None = None


@cache
def space() -> ControlSpace:
    return default_space()


@cache
def iris_names() -> tuple[str, ...]:
    from puppeteer.face.eyes import default_config
    return tuple(default_config().irises)


def defaults() -> dict[str, object]:
    """The settings of an item the spec leaves alone (the iris colour is the config's default)."""
    from puppeteer.face.eyes import default_config
    return {**DEFAULTS, "iris": default_config().default_iris}


def kind_of(name: str) -> Kind:
    """The Kind of factor ``name``; UserError naming the valid factors for an unknown one."""
    from puppeteer.render.camera import VIEWS
    fixed = {
        "face": Kind("text"), "lod": Kind("integer", choices=LODS), "view": Kind("text", choices=tuple(VIEWS)),
        "size": Kind("text"), "antialias": Kind("text", choices=ANTIALIAS),
        "iris": Kind("text", choices=iris_names()), "combine": Kind("text", choices=tuple(COMBINE)),
        "dc": Kind("number", 1e-6, 1.0), "wrinkles": Kind("boolean"),
        "expression": Kind("text", choices=(NEUTRAL,) + space().expressions),
        "au": Kind("text", choices=(NEUTRAL,) + space().action_units),
        "intensity": Kind("number", 0.0, 1.0), "background": Kind("text"),
    }
    if name in fixed:
        return fixed[name]
    if name.partition(":")[0] in CATEGORICAL:
        target = space().check_target(name)        # its own message: unknown action unit 'AU99'
    try:
        target = space().check_target(name)
    except UserError:
        raise unknown_name("factor", name, list(SETTINGS) + space().targets()) from None
    if ":" in target:
        return Kind("number", 0.0, 1.0)
    control = space().control(target)
    return Kind("number", control.low, control.high)


def check_value(name: str, value: object) -> object:
    """``value`` as factor ``name`` takes it (ints of a number factor become floats); UserError
    with the valid values otherwise."""
    kind = kind_of(name)
    if kind.kind == "number":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise UserError(f"expected a number for {name}, got {value!r}")
        if not kind.low <= value <= kind.high:
            raise UserError(f"{value:g} is outside [{kind.low:g}, {kind.high:g}] for {name}")
        return float(value)
    if kind.kind == "boolean":
        if not isinstance(value, bool):
            raise UserError(f"expected true or false for {name}, got {value!r}")
        return value
    if kind.kind == "integer":
        choices = kind.choices or ()
        if isinstance(value, bool) or not isinstance(value, int) or value not in choices:
            raise UserError(f"bad {name} {value!r}; valid: {', '.join(map(str, choices))}")
        return value
    if not isinstance(value, str):
        raise UserError(f"expected a string for {name}, got {value!r}")
    if kind.choices is not None and value not in kind.choices:
        raise unknown_name(name, value, kind.choices)
    if name == "size":
        from puppeteer.render.size import parse_size
        parse_size(value)
    if name == "background":
        return background(value)
    return value


def background(value: str) -> str:
    """A ``background`` value in the one spelling its id is made from (``#00FF00`` and
    ``00ff00`` are the same item, ``#00ff00``); UserError naming the valid forms."""
    from puppeteer.render.background import BACKDROP_CHOICES, parse_backdrop
    try:
        return str(parse_backdrop(value))
    except UserError:
        raise UserError(f"bad background {value!r}; valid: {BACKDROP_CHOICES}") from None


def is_setting(name: str) -> bool:
    return name in SETTINGS
