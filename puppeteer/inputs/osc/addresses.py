"""The OSC address space (docs/osc.md): OSC messages to ControlEvents, and direct face targets.

Every numeric argument of every message becomes one ControlEvent whose control is the OSC
address (``/1/fader3``), or ``<address>#<i>`` for the i-th argument of a message with several
(``/1/xy1#0``, ``/1/xy1#1`` from a TouchOSC XY pad; ``#`` cannot occur in an OSC address, so the
names never clash). Such free addresses are mapped like any other control.

Addresses under ``/puppeteer/`` name a face target directly, so a script or a TouchOSC layout
can drive the face with no mapping file:

- ``/puppeteer/muscle/<name> f`` and ``/puppeteer/control/<name> f``: that face control,
- ``/puppeteer/au/<n> f``: action unit intensity ``au:AU<n>``,
- ``/puppeteer/expression/<name> f``: expression intensity,
- ``/puppeteer/jaw f``: ``jaw_open``,
- ``/puppeteer/gaze x y`` (or ``/puppeteer/gaze/x f``, ``/puppeteer/gaze/y f``): gaze, -1..1.

``direct_target`` resolves such an event to (target, level); checking the name against the rig
is the face state's job, so this module knows no muscle names.
"""

from __future__ import annotations

import math

PREFIX = "/puppeteer/"
SIGNED = ("/puppeteer/gaze#0", "/puppeteer/gaze#1", "/puppeteer/gaze/x", "/puppeteer/gaze/y")


def control_names(address: str, count: int) -> list[str]:
    """The control name of each of a message's ``count`` numeric arguments."""
    return [address] if count == 1 else [f"{address}#{i}" for i in range(count)]


def normalise(control: str, value: float) -> float:
    """0..1 for ControlEvent.value: signed gaze -1..1 maps to 0..1, everything else is clipped."""
    if control in SIGNED:
        value = (value + 1.0) / 2.0
    return min(1.0, max(0.0, value))


def numeric(arg) -> float | None:
    """An OSC argument as a finite float, or None (strings, blobs, NaN, infinity)."""
    if isinstance(arg, bool):
        return 1.0 if arg else 0.0
    if isinstance(arg, (int, float)) and math.isfinite(arg):
        return float(arg)
    return None


def direct_target(control: str, raw: float) -> tuple[str, float] | None:
    """(face target, level) for an address under /puppeteer/, else None (a free address)."""
    if not control.startswith(PREFIX):
        return None
    path = control[len(PREFIX):]
    if path in ("gaze#0", "gaze/x"):
        return "gaze_x", max(-1.0, min(1.0, raw))
    if path in ("gaze#1", "gaze/y"):
        return "gaze_y", max(-1.0, min(1.0, raw))
    level = max(0.0, min(1.0, raw))
    if path == "jaw":
        return "jaw_open", level
    kind, _, name = path.partition("/")
    if not name or "/" in name or "#" in name:
        return None
    if kind in ("muscle", "control"):
        return name, level
    if kind == "expression":
        return f"expression:{name}", level
    if kind == "au":
        number = name.upper().removeprefix("AU")
        # ASCII digits only, at most 3 ("١٢".isdigit() is true; FACS numbers stay below 100)
        ok = number.isascii() and number.isdigit() and len(number) <= 3
        return (f"au:AU{int(number)}", level) if ok else None
    return None
