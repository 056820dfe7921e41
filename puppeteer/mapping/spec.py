"""Every option a mapping entry may carry: its default, its check, and one line of doc.

Table-driven, like mido's message specs: the loader validates each key against ``OPTIONS``
(so an unknown key gets 'did you mean' hints), ``docs/mappings.md`` documents the same table,
and a test keeps the two in step. A check returns the normalised value or raises ValueError with
a message that names what was expected.
"""

from __future__ import annotations

import math

from dataclasses import dataclass
from typing import Any, Callable

from puppeteer.mapping import combine, envelopes, relative, takeover
from puppeteer.mapping.curves import CURVES, check_table

MODES = ("absolute", "relative") + envelopes.MODES
ON_LOST = ("hold", "neutral")
ACTIONS = ("record", "neutral", "preset", "blink", "learn", "screenshot", "overlay", "panel",
           "fullscreen", "quit", "bank", "play", "seek", "goto", "loop", "speed")   # the last five: a take's transport
SMOOTHING_KEYS = ("min_cutoff", "beta", "d_cutoff")


def _number(low: float | None = None, high: float | None = None, above: float | None = None):
    def check(v: Any) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"expected a number, got {v!r}")
        v = float(v)
        if not math.isfinite(v):
            raise ValueError(f"expected a finite number, got {v!r}")
        if (low is not None and v < low) or (high is not None and v > high) or (above is not None and v <= above):
            bounds = f"> {above}" if above is not None else f"in {low}..{high}" if high is not None else f">= {low}"
            raise ValueError(f"expected a number {bounds}, got {v:g}")
        return v
    return check


def _bool(v: Any) -> bool:
    if not isinstance(v, bool):
        raise ValueError(f"expected true or false, got {v!r}")
    return v


def _string(v: Any) -> str:
    if not isinstance(v, str) or not v:
        raise ValueError(f"expected a non-empty string, got {v!r}")
    return v


def _choice(choices: tuple[str, ...]):
    def check(v: Any) -> str:
        if v not in choices:
            raise ValueError(f"unknown value {v!r}; valid: {', '.join(choices)}")
        return v
    return check


def _pair(unit: bool):
    def check(v: Any) -> tuple[float, float]:
        if not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)):
            raise ValueError(f"expected [low, high], got {v!r}")
        lo, hi = float(v[0]), float(v[1])
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise ValueError(f"expected finite numbers, got {v!r}")
        if lo == hi:
            raise ValueError(f"low and high must differ, got {v!r}")
        if unit and not (0.0 <= lo < hi <= 1.0):
            raise ValueError(f"expected 0 <= low < high <= 1, got {v!r}")
        return lo, hi
    return check


def _channel(v: Any) -> int | None:
    if v in ("any", "*"):
        return None
    if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 16:
        raise ValueError(f"expected a MIDI channel 1..16 or \"any\", got {v!r}")
    return v


def _curve(v: Any):
    if isinstance(v, list):
        return check_table(v)
    if v == "table":
        raise ValueError('a table curve is written as the points themselves: curve = [[0, 0], [1, 1]]')
    return _choice(tuple(c for c in CURVES if c != "table"))(v)


def _smoothing(v: Any) -> dict[str, float] | None:
    if isinstance(v, bool):
        return {} if v else None
    if not isinstance(v, dict):
        raise ValueError(f"expected true, false or {{ min_cutoff = .., beta = .., d_cutoff = .. }}, got {v!r}")
    for key in v:
        if key not in SMOOTHING_KEYS:
            raise ValueError(f"unknown smoothing key {key!r}; valid: {', '.join(SMOOTHING_KEYS)}")
    return {k: _number(above=0.0)(x) if k != "beta" else _number(low=0.0)(x) for k, x in v.items()}


def _targets(v: Any) -> tuple[str, ...]:
    if not (isinstance(v, list) and v and all(isinstance(t, str) and t for t in v)):
        raise ValueError(f"expected a list of target names, got {v!r}")
    return tuple(v)


@dataclass(frozen=True)
class Option:
    default: Any
    check: Callable[[Any], Any]
    doc: str


OPTIONS: dict[str, Option] = {
    "device": Option(None, _string, "device selector: a profile name, a port name or an fnmatch pattern"),
    "control": Option(None, _string, "the control: a profile control name (fader1) or an address (cc:1:7)"),
    "channel": Option(None, _channel, "MIDI channel filter 1..16, or \"any\"; overrides the address's channel"),
    "target": Option(None, _string, "one target: a face control, expression:<name> or au:<AUn>"),
    "targets": Option(None, _targets, "several targets driven together"),
    "action": Option(None, _string, "an app action instead of a target: " + ", ".join(ACTIONS) + " (preset:<name>)"),
    "label": Option(None, _string, "a short name shown in the overlay"),
    "mode": Option(None, _choice(MODES), "absolute, relative (endless encoder), momentary, toggle or trigger"),
    "in": Option((0.0, 1.0), _pair(True), "input range [low, high] of the control's 0..1 travel"),
    "out": Option(None, _pair(False), "output range [low, high] in target units; default the target's range"),
    "invert": Option(False, _bool, "reverse the control's direction"),
    "curve": Option("linear", _curve, "linear, gamma, s-curve, or a table [[x, y], ...]"),
    "gamma": Option(2.0, _number(above=0.0), "exponent of the gamma curve"),
    "steepness": Option(2.0, _number(above=0.0), "steepness of the s-curve (1 = linear)"),
    "deadzone": Option(0.0, _number(0.0, 0.45), "dead zone at both ends of the travel"),
    "center_deadzone": Option(0.0, _number(0.0, 0.45), "dead zone around the centre (pitch bend, sticks)"),
    "jitter": Option(0.0, _number(0.0, 0.5), "hysteresis band: ignore moves smaller than this"),
    "smoothing": Option(None, _smoothing, "one-euro filter: true, or { min_cutoff, beta, d_cutoff }"),
    "slew": Option(0.0, _number(low=0.0), "slew limit in units of the 0..1 range per second (0 = off)"),
    "takeover": Option("jump", _choice(takeover.MODES), "soft takeover: jump, pickup or scaled"),
    "pickup_band": Option(0.02, _number(0.0, 0.5), "how close counts as 'reached' for pickup and scaled"),
    "combine": Option("latest", _choice(combine.MODES), "several sources on one target: latest, max or sum"),
    "encoding": Option("twos_complement", _choice(relative.ENCODINGS), "relative encoder encoding"),
    "step": Option(1.0 / 127.0, _number(above=0.0), "relative mode: change per encoder click"),
    "velocity": Option(True, _bool, "buttons and notes: intensity from velocity (else full)"),
    "attack": Option(0.05, _number(low=0.0), "trigger envelope attack in seconds"),
    "hold": Option(0.15, _number(low=0.0), "trigger envelope hold in seconds"),
    "release": Option(0.4, _number(low=0.0), "trigger envelope release in seconds"),
    "feedback": Option(False, _bool, "send the target's value back to the control (LEDs, motor faders)"),
    "on_lost": Option("hold", _choice(ON_LOST), "when the device is lost: hold the value or ease to neutral"),
    "ease": Option(0.5, _number(low=0.0), "seconds to ease to neutral when on_lost = \"neutral\""),
}

#: options that say what a binding is, not how it transforms; not inheritable from [defaults]
IDENTITY = ("control", "target", "targets", "action", "label", "channel")
TOP_LEVEL = ("version", "title", "doc", "device", "defaults", "map")


@dataclass(frozen=True)
class BindingSpec:
    """One validated ``[[map]]`` entry, names resolved."""

    index: int             # position in the file (0-based)
    line: int              # line of its [[map]] header
    device: str | None
    control: str           # as written
    address: str           # resolved device address (or the control name for non-MIDI sources)
    targets: tuple[str, ...]
    action: str | None
    action_arg: str | None
    mode: str
    options: dict[str, Any]

    def __getitem__(self, key: str) -> Any:
        return self.options[key]
