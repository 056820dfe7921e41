"""Source URLs for HID pads, for the ``open_source`` scheme table.

- ``hid:054c:09cc`` (``?serial=...``), ``hid:*`` or ``hid:`` (the first game pad, ``?index=n``),
  ``hid:path=/dev/hidraw3``: a real pad through hidapi;
- ``hidreplay:take.txt?speed=1&loop=1&pad=054c:09cc``: a hid-recorder file replayed through the
  same adapter;
- ``sim:gamepad?speed=1`` (``recording=FILE``): the demo DualShock 4 take in
  ``devices/recordings/``, looped.

Each says which profile its pad has (``identify``): by the VID:PID of the URL, of ``pad=``, or
of the recording's ``I:`` line.
"""

from __future__ import annotations

from typing import Any

from puppeteer import resources
from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.hid.adapter import SELECTOR_OPTIONS, HidSource, PadSelector
from puppeteer.inputs.hid.profile import load_profiles
from puppeteer.inputs.hid.replay import ReplayBackend, recorded_ids
from puppeteer.inputs.url import Option, Scheme

DEMO = ("recordings", "dualshock4-demo.txt")
HID_FORM = "hid:[VID:PID|*|path=/dev/hidrawN][?serial=S&index=N]"
REPLAY_FORM = "hidreplay:FILE[?speed=1&loop=1&pad=VID:PID]"
GAMEPAD_FORM = "sim:gamepad[?speed=1&recording=FILE]"
REPLAY_OPTIONS = {"speed": Option("number", 1.0, 0.0, 1000.0), "loop": Option("flag", False),
                  "pad": Option("text", "*")}
GAMEPAD_OPTIONS = {"speed": Option("number", 1.0, 0.0, 1000.0), "recording": Option("text", None)}


def profile_of_ids(vendor_id: int | None, product_id: int | None) -> str | None:
    """The name of the HID profile in ``devices/`` that lists this VID:PID, if any."""
    if vendor_id is None or product_id is None:
        return None
    for profile in load_profiles():
        if profile.matches(vendor_id, product_id):
            return profile.name
    return None


def open_hid(rest: str, options: dict[str, Any], queue: EventQueue) -> HidSource:
    return HidSource(queue, PadSelector.of(rest, options["serial"], options["index"]))


def identify_hid(rest: str, options: dict[str, Any]) -> str | None:
    selector = PadSelector.of(rest)
    return profile_of_ids(selector.vendor_id, selector.product_id)


def open_replay(rest: str, options: dict[str, Any], queue: EventQueue) -> HidSource:
    if not rest:
        raise UserError(f"hidreplay: needs a file, e.g. hidreplay:take.txt?speed=1&loop=1; form: {REPLAY_FORM}")
    backend = ReplayBackend(rest, speed=options["speed"], loop=options["loop"])
    return HidSource(queue, PadSelector.of(options["pad"]), backend=backend, name=f"hidreplay:{rest}")


def identify_replay(rest: str, options: dict[str, Any]) -> str | None:
    if options["pad"] not in ("", "*"):
        return identify_hid(options["pad"], {})
    ids = recorded_ids(rest) if rest else None
    return profile_of_ids(*ids) if ids else None


def _recording(options: dict[str, Any]) -> str:
    return options["recording"] or str(resources.device_path(*DEMO))


def open_sim_gamepad(rest: str, options: dict[str, Any], queue: EventQueue) -> HidSource:
    backend = ReplayBackend(_recording(options), speed=options["speed"], loop=True)
    return HidSource(queue, PadSelector.of("*"), backend=backend, name="sim:gamepad")


def identify_sim_gamepad(rest: str, options: dict[str, Any]) -> str | None:
    ids = recorded_ids(_recording(options))      # the demo take is a DualShock 4's
    return profile_of_ids(*ids) if ids else None


UNKNOWN_PAD = ("no HID profile in devices/ lists its VID:PID, or the URL names none "
               "(write hid:VID:PID; `puppeteer devices` lists the pads)")
SCHEMES = {"hid": Scheme(open_hid, HID_FORM, SELECTOR_OPTIONS, identify_hid, UNKNOWN_PAD),
           "hidreplay": Scheme(open_replay, REPLAY_FORM, REPLAY_OPTIONS, identify_replay)}
SIMULATORS = {"gamepad": Scheme(open_sim_gamepad, GAMEPAD_FORM, GAMEPAD_OPTIONS, identify_sim_gamepad)}
