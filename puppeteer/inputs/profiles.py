"""Device profiles: one TOML file per known controller in ``devices/``.

A profile names a device's controls (``fader1``, ``knob3``, ``play``) and says how to recognise
the device (port-name patterns for MIDI; the HID and serial adapters add their own keys, such as
vendor and product ids, which this loader keeps in ``data`` untouched). Mappings then say
``control = "fader1"`` instead of ``cc:1:0``, and a default mapping per profile gives a face rig
that works out of the box. The file format::

    name = "nanokontrol2"          # the id used in mappings and on the command line
    title = "Korg nanoKONTROL2"
    kind = "midi"
    ports = ["*nanoKONTROL2*"]     # fnmatch patterns, case-insensitive, on the port name
    output_ports = [...]           # optional, for feedback; defaults to ``ports``
    mapping = "nanokontrol2.toml"  # default mapping in configs/mappings/
    [controls]
    fader1 = { address = "cc:1:0", type = "fader" }
    solo1 = { address = "cc:1:32", type = "button", feedback = true }

Control types: fader, knob, encoder (endless; ``encoding`` for relative ones), button, pad
(velocity-sensitive), wheel, axis. ``feedback`` says the control can show a value (LED, ring,
motor); ``on``/``off`` give the values that light/unlight an LED (default 127/0).
"""

from __future__ import annotations

import fnmatch
import tomllib
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from puppeteer import resources
from puppeteer.errors import UserError, unknown_name
from puppeteer.inputs.midi import address as midi_address

TYPES = ("fader", "knob", "encoder", "button", "pad", "wheel", "axis")


@dataclass(frozen=True)
class ProfileControl:
    name: str
    address: str
    type: str = "fader"
    feedback: bool = False
    encoding: str | None = None
    on: int = 127
    off: int = 0


@dataclass(frozen=True)
class Profile:
    name: str
    title: str
    kind: str
    ports: tuple[str, ...]
    output_ports: tuple[str, ...]
    mapping: str | None
    controls: dict[str, ProfileControl]
    path: Path | None = None
    data: dict = field(default_factory=dict, repr=False, compare=False)

    def mapping_path(self) -> Path | None:
        """The profile's default mapping in configs/mappings/, if it names one."""
        return resources.config_path("mappings", self.mapping) if self.mapping else None

    def matches(self, port_name: str) -> bool:
        low = port_name.lower()
        return any(fnmatch.fnmatchcase(low, p.lower()) for p in self.ports)

    def matches_output(self, port_name: str) -> bool:
        low = port_name.lower()
        return any(fnmatch.fnmatchcase(low, p.lower()) for p in self.output_ports)

    def address_of(self, control: str) -> str:
        """The device address of a control name (an address is returned as it is)."""
        if control in self.controls:
            return self.controls[control].address
        if self.kind == "midi" and midi_address.is_address(control):
            return control
        raise unknown_name(f"control of {self.title}", control, self.controls)

    def name_of(self, address: str) -> str | None:
        for c in self.controls.values():
            if c.address == address:
                return c.name
        return None

    def control_at(self, address: str) -> ProfileControl | None:
        name = self.name_of(address)
        return self.controls[name] if name else None


def parse_profile(path: Path, data: dict) -> Profile:
    """Build a profile from parsed TOML; UserError naming the file for anything wrong.

    MIDI profiles are checked strictly (every control needs a valid address and type). Profiles
    of other kinds belong to their adapters: their controls are kept as far as they fit
    (a control without an address is addressed by its name) and the rest stays in ``data``.
    """
    if not isinstance(data.get("name"), str):
        raise UserError(f"{path}: profile needs 'name' (str)")
    kind = data.get("kind", "midi")
    strict = kind == "midi"
    table = data.get("controls", {} if not strict else None)
    if not isinstance(table, dict):
        raise UserError(f"{path}: profile needs 'controls' (a table of control names)")
    controls: dict[str, ProfileControl] = {}
    for cname, spec in table.items():
        spec = {"address": spec} if isinstance(spec, str) else dict(spec) if isinstance(spec, dict) else {}
        ctype = spec.get("type", "fader")
        if strict and ctype not in TYPES:
            raise unknown_name(f"control type in {path} ({cname})", ctype, TYPES)
        if strict and "address" not in spec:
            raise UserError(f"{path}: control {cname!r} has no address")
        if strict:
            try:
                midi_address.parse(spec["address"])
            except ValueError as exc:
                raise UserError(f"{path}: control {cname!r}: {exc}") from None
        controls[cname] = ProfileControl(cname, str(spec.get("address", cname)), str(ctype),
                                         bool(spec.get("feedback", False)), spec.get("encoding"),
                                         int(spec.get("on", 127)), int(spec.get("off", 0)))
    ports = tuple(data.get("ports", ()))
    return Profile(data["name"], data.get("title", data["name"]), kind, ports,
                   tuple(data.get("output_ports", ports)), data.get("mapping"), controls, path, data)


def load_profile(path: Path) -> Profile:
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: {exc}") from None
    return parse_profile(path, data)


@lru_cache(maxsize=8)
def _load_folder(folder: Path) -> dict[str, Profile]:
    out: dict[str, Profile] = {}
    for path in sorted(folder.glob("*.toml")):
        profile = load_profile(path)
        out[profile.name] = profile
    return out


def profiles(folder: Path | None = None) -> dict[str, Profile]:
    """Every profile in ``devices/`` (or ``folder``) by name."""
    return dict(_load_folder(folder or resources.folder("devices")))


def get(name: str, folder: Path | None = None) -> Profile:
    found = profiles(folder)
    key = name.lower()
    for profile in found.values():
        if profile.name.lower() == key:
            return profile
    raise unknown_name("device profile", name, found)


def match_port(port_name: str, kind: str = "midi", folder: Path | None = None) -> Profile | None:
    """The first profile of ``kind`` whose port patterns match ``port_name``."""
    for profile in profiles(folder).values():
        if profile.kind == kind and profile.matches(port_name):
            return profile
    return None
