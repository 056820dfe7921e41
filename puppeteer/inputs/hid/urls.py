"""Source URLs for HID pads, for the ``open_source`` scheme table.

- ``hid:054c:09cc`` (``?serial=...``), ``hid:*`` or ``hid:`` (the first game pad, ``?index=n``),
  ``hid:path=/dev/hidraw3``: a real pad through hidapi;
- ``hidreplay:take.txt?speed=1&loop=1&pad=054c:09cc``: a hid-recorder file replayed through the
  same adapter;
- ``sim:gamepad?speed=1`` (``recording=FILE``): the demo DualShock 4 take in
  ``devices/recordings/``, looped.
"""

from __future__ import annotations

from urllib.parse import parse_qs, urlsplit

from puppeteer import resources
from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.hid.adapter import HidSource
from puppeteer.inputs.hid.replay import ReplayBackend

DEMO = ("recordings", "dualshock4-demo.txt")


def _query(text: str) -> tuple[str, dict[str, str]]:
    parts = urlsplit(f"x:{text}")
    return parts.path, {k: v[-1] for k, v in parse_qs(parts.query).items()}


def _number(query: dict[str, str], key: str, default: float) -> float:
    try:
        return float(query.get(key, default))
    except ValueError:
        raise UserError(f"bad {key}={query[key]!r}; expected a number") from None


def open_hid(spec: str, queue: EventQueue) -> HidSource:
    return HidSource(queue, spec)


def open_replay(spec: str, queue: EventQueue) -> HidSource:
    path, query = _query(spec)
    if not path:
        raise UserError("hidreplay: needs a file, e.g. hidreplay:take.txt?speed=1&loop=1")
    backend = ReplayBackend(path, speed=_number(query, "speed", 1.0), loop=query.get("loop", "0") in ("1", "true", "yes"))
    return HidSource(queue, query.get("pad", "*"), backend=backend, name=f"hidreplay:{path}")


def open_sim_gamepad(spec: str, queue: EventQueue) -> HidSource:
    _, query = _query(spec)
    path = query.get("recording") or str(resources.device_path(*DEMO))
    backend = ReplayBackend(path, speed=_number(query, "speed", 1.0), loop=True)
    # the demo take is recorded as a DualShock 4, so any profile of that pad applies
    return HidSource(queue, "*", backend=backend, name="sim:gamepad")


SCHEMES = {"hid": (open_hid, "hid:[VID:PID|*|path=/dev/hidrawN][?serial=S&index=N]"),
           "hidreplay": (open_replay, "hidreplay:FILE[?speed=1&loop=1&pad=VID:PID]")}
SIMULATORS = {"gamepad": (open_sim_gamepad, "sim:gamepad[?speed=1&recording=FILE]")}
