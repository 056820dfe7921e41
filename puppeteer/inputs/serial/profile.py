"""Serial slider-box profiles: protocol, baud rate, USB IDs for discovery, channel names.

A serial profile is a TOML file in ``devices/`` with ``kind = "serial"``, in the common profile
format (``name``, ``title``, ``kind``, ``[controls]`` of ``name = { address = "<channel>",
type = "fader" }``; channels count from 0). Serial keys: ``protocol`` (deej, numbers, framed,
firmata), ``baud``, ``ids`` (USB ``"2341:0043"`` pairs the port discovery matches), ``range``
(for ``numbers``; the top value for the others), ``channels``. ``make_packetizer`` builds the
protocol reader a profile (or a URL's query) asks for.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from puppeteer import resources
from puppeteer.errors import UserError, unknown_name
from puppeteer.inputs.serial.firmata import FirmataPacketizer
from puppeteer.inputs.serial.framed import FramedPacketizer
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
    """A fresh reader for ``protocol``; UserError naming the valid ones otherwise."""
    if protocol == "deej":
        return DeejLines(channels)
    if protocol == "numbers":
        try:
            return NumberLines(low, high, channels)
        except ValueError as exc:
            raise UserError(str(exc)) from None
    if protocol == "framed":
        return FramedPacketizer(channels, maximum=int(high))
    if protocol == "firmata":
        return FirmataPacketizer(channels or 6, maximum=int(high))
    raise unknown_name("serial protocol", protocol, PROTOCOLS)


def _ids(path: Path, items) -> tuple[tuple[int, int], ...]:
    out = []
    for text in items:
        vid, _, pid = str(text).partition(":")
        try:
            out.append((int(vid, 16), int(pid, 16)))
        except ValueError:
            raise UserError(f"{path}: bad USB id {text!r}; expected VID:PID in hex like 2341:0043") from None
    return tuple(out)


def load_profile(path: Path) -> SerialProfile | None:
    """Read one profile; None when it describes another kind of device."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: {exc}") from None
    if data.get("kind") != "serial":
        return None
    try:
        low, high = (float(v) for v in data.get("range", [0, 1023]))
        names = {int(spec["address"]): str(name) for name, spec in data.get("controls", {}).items()}
        profile = SerialProfile(str(data["name"]), str(data.get("title", data["name"])),
                                str(data.get("protocol", "deej")), int(data.get("baud", 9600)),
                                _ids(path, data.get("ids", [])), low, high,
                                int(data["channels"]) if "channels" in data else (len(names) or None),
                                names, path)
    except (KeyError, TypeError, ValueError) as exc:
        raise UserError(f"{path}: bad serial profile entry {exc}; needs name, and channel "
                        f"addresses that are numbers") from None
    if profile.protocol not in PROTOCOLS:
        raise UserError(f"{path}: {unknown_name('serial protocol', profile.protocol, PROTOCOLS)}")
    return profile


def load_profiles(folder: Path | None = None) -> list[SerialProfile]:
    folder = folder or resources.folder("devices")
    return [p for p in (load_profile(path) for path in sorted(folder.glob("*.toml"))) if p]


def get(name: str, profiles: list[SerialProfile] | None = None) -> SerialProfile:
    profiles = load_profiles() if profiles is None else profiles
    for p in profiles:
        if p.name.lower() == name.lower():
            return p
    raise unknown_name("serial device profile", name, [p.name for p in profiles])
