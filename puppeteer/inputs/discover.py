"""What input devices this machine has, for ``puppeteer devices`` and the live app's auto-detect.

Each input kind registers a lister that returns what it sees (``Found`` rows) or raises
``Unavailable`` with the one line that says why the whole kind is missing (no ALSA sequencer,
no hidraw access ...). MIDI is built in; the HID and serial adapters add their own listers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable


class Unavailable(Exception):
    """This kind of input cannot work here; ``str(exc)`` is the one line to show."""


@dataclass(frozen=True)
class Found:
    kind: str                 # "midi", "hid", "serial" ...
    name: str                 # port or device name as the OS reports it
    direction: str = ""       # e.g. "in", "in/out"
    profile: str | None = None
    url: str = ""             # what open_source() accepts for it


LISTERS: dict[str, Callable[[], list[Found]]] = {}


def register_lister(kind: str, lister: Callable[[], list[Found]]) -> None:
    LISTERS[kind] = lister


def list_midi(backend_name: str | None = None) -> list[Found]:
    from puppeteer.inputs import profiles
    from puppeteer.inputs.midi import backend
    try:
        inputs = backend.input_names(backend_name)
        outputs = set(backend.output_names(backend_name))
    except backend.MidiUnavailable as exc:
        raise Unavailable(str(exc)) from None
    found = []
    for name in inputs:
        profile = profiles.match_port(name)
        found.append(Found("midi", name, "in/out" if name in outputs else "in",
                           profile.name if profile else None, f"midi:{name}"))
    return found


register_lister("midi", list_midi)


def _list_hid() -> list[Found]:
    from puppeteer.inputs.hid.listing import list_hid
    return list_hid()


def _list_serial() -> list[Found]:
    from puppeteer.inputs.serial.ports import list_serial_found
    return list_serial_found()


register_lister("hid", _list_hid)
register_lister("serial", _list_serial)
