"""Serial slider-box profiles: protocol, baud rate, USB IDs for discovery, channel names.

A serial profile is a TOML file in ``devices/`` with ``kind = "serial"``, in the common profile
format (``name``, ``title``, ``kind``, ``[controls]`` of ``name = { address = "<channel>",
type = "fader" }``; channels count from 0). Serial keys: ``protocol`` (deej, numbers, framed,
firmata), ``baud``, ``ids`` (USB ``"2341:0043"`` pairs the port discovery matches), ``range``
(for ``numbers``; the top value for the others), ``channels``. ``make_packetizer`` builds the
protocol reader a profile (or a URL's query) asks for.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from puppeteer import resources
from puppeteer.inputs import profiles as common
from puppeteer.inputs.hid.profile import vid_pid
from puppeteer.errors import UserError, unknown_name
from puppeteer.inputs.serial.firmata import MAX_ANALOG_PINS, FirmataPacketizer
from puppeteer.inputs.serial.framed import MAX_CHANNELS as MAX_FRAME_CHANNELS, FramedPacketizer
from puppeteer.inputs.serial.lines import DeejLines, NumberLines

PROTOCOLS = ("deej", "numbers", "framed", "firmata")


@dataclass
class SerialProfile:
    name: str
    title: str = ""
    protocol: str = "deej"
    baud: int = 9600
    ids: tuple[tuple[int, int], ...] = ()
    low: float = 0.0
    high: float = 1023.0
    channels: int | None = None
    names: dict[int, str] = field(default_factory=dict)
    path: Path | None = None

    def channel_name(self, index: int) -> str:
        return self.names.get(index, f"channel{index + 1}")


def make_packetizer(protocol: str, channels: int | None = None, low: float = 0.0,
                    high: float = 1023.0):
    """A fresh reader for ``protocol``; UserError naming the valid ones otherwise, or naming the
    limit a channel count or full scale breaks (a zero full scale would divide by zero)."""
    if channels is not None and channels < 1:
        raise UserError(f"serial: channels must be at least 1, not {channels}")
    if protocol == "deej":
        return DeejLines(channels)
    if protocol == "numbers":
        try:
            return NumberLines(low, high, channels)
        except ValueError as exc:
            raise UserError(str(exc)) from None
    if protocol in ("framed", "firmata") and not 1 <= high <= 0xFFFF:
        raise UserError(f"{protocol}: the range's high end is the raw full scale, 1..65535, not {high:g}")
    if protocol == "framed":
        if channels is not None and not 1 <= channels <= MAX_FRAME_CHANNELS:
            raise UserError(f"framed: channels must be 1..{MAX_FRAME_CHANNELS}, not {channels}")
        return FramedPacketizer(channels, maximum=int(high))
    if protocol == "firmata":
        if channels is not None and not 1 <= channels <= MAX_ANALOG_PINS:
            raise UserError(f"firmata: channels (analog pins) must be 1..{MAX_ANALOG_PINS}, not {channels}")
        return FirmataPacketizer(channels or 6, maximum=int(high))
    raise unknown_name("serial protocol", protocol, PROTOCOLS)


def load_profile(path: Path) -> SerialProfile | None:
    """Read one profile; None when it describes another kind of device."""
    doc = common.read_profile(path)
    base = common.parse_profile(path, doc)        # the common keys and controls, checked
    if base.kind != "serial":
        return None
    top = doc.root
    low, high = top.numbers("range", 2, default=(0.0, 1023.0))
    names = {}
    for name, control in base.controls.items():
        if not control.address.isdigit():
            raise top.table("controls").error(name, f"the address of a serial control is its channel number "
                                                    f"counting from 0, like \"0\"; got {control.address!r}")
        names[int(control.address)] = name
    channels = top.integer("channels", 1, 64) if "channels" in top else (len(names) or None)
    return SerialProfile(base.name, base.title, top.string("protocol", "deej", choices=PROTOCOLS,
                                                           kind="serial protocol"),
                         top.integer("baud", 50, 10_000_000, 9600),
                         tuple(vid_pid(top, "ids", i, "USB id", "2341:0043") for i in top.strings("ids", [])),
                         low, high, channels, names, path)


def load_profiles(folder: Path | None = None) -> list[SerialProfile]:
    folder = folder or resources.folder("devices")
    return [p for p in (load_profile(path) for path in sorted(folder.glob("*.toml"))) if p]


def get(name: str, profiles: list[SerialProfile] | None = None) -> SerialProfile:
    profiles = load_profiles() if profiles is None else profiles
    for p in profiles:
        if p.name.lower() == name.lower():
            return p
    raise unknown_name("serial device profile", name, [p.name for p in profiles])
