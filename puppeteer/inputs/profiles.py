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
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from puppeteer import configfile, resources
from puppeteer.errors import unknown_name
from puppeteer.inputs.midi import address as midi_address

TYPES = ("fader", "knob", "encoder", "button", "pad", "wheel", "axis")
COMMON = ("name", "title", "kind", "ports", "output_ports", "mapping", "controls")
KIND_KEYS = {                    # the keys each kind's adapter reads (hid/profile.py, serial/profile.py)
    "midi": (),
    "hid": ("ids", "sticks", "triggers", "invert", "calibration", "trigger_dead_zone"),
    "serial": ("protocol", "baud", "ids", "range", "channels"),
}
CONTROL_KEYS = ("address", "type", "feedback", "encoding", "on", "off")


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


def parse_profile(path: Path, data: configfile.Document | dict) -> Profile:
    """Build a profile from the parsed file; a ConfigError naming the file and key for anything wrong.

    The keys of every kind are checked here (``KIND_KEYS``); MIDI controls are checked strictly
    (every control needs a valid address). Controls of other kinds belong to their adapters: a
    control without an address is addressed by its name, and the kind's own keys stay in ``data``.
    """
    doc = data if isinstance(data, configfile.Document) else configfile.Document(Path(path), "", data)
    top = doc.root
    kind = top.string("kind", "midi", choices=KIND_KEYS, kind="device kind")
    top.check_keys(COMMON + KIND_KEYS[kind])
    if not isinstance(doc.data.get("name"), str):
        raise top.error("name", "profile needs 'name' (str)")
    name = top.string("name")
    strict = kind == "midi"
    if strict and "controls" not in top:
        raise top.error(None, "profile needs 'controls' (a table of control names)")
    table = top.table("controls", {})
    controls: dict[str, ProfileControl] = {}
    for cname, spec in table.data.items():
        if isinstance(spec, str):
            spec = {"address": spec}
            c = configfile.Table(doc, table.keypath + (cname,), spec)
        else:
            c = table.table(cname)
        c.check_keys(CONTROL_KEYS)
        ctype = c.string("type", "fader", choices=TYPES, kind="control type")
        if strict and "address" not in c:
            raise c.error(None, f"control {cname!r} has no address")
        address = c.string("address", cname)
        if strict:
            try:
                midi_address.parse(address)
            except ValueError as exc:
                raise c.error("address", f"control {cname!r}: {exc}") from None
        controls[cname] = ProfileControl(cname, address, ctype, c.boolean("feedback", False),
                                         c.string("encoding", None), c.integer("on", 0, 16383, 127),
                                         c.integer("off", 0, 16383, 0))
    ports = tuple(top.strings("ports", []))
    return Profile(name, top.string("title", name), kind, ports,
                   tuple(top.strings("output_ports", list(ports))), top.string("mapping", None), controls,
                   Path(path), doc.data)


def read_profile(path: Path) -> configfile.Document:
    """The parsed profile file (the HID and serial loaders read through this too)."""
    return configfile.read(path, "device profile", "a profile needs name, kind and [controls]")


def load_profile(path: Path) -> Profile:
    return parse_profile(path, read_profile(path))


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


def find(name: str, folder: Path | None = None) -> Profile | None:
    """The profile called ``name`` (any case), or None."""
    key = name.lower()
    for profile in profiles(folder).values():
        if profile.name.lower() == key:
            return profile
    return None


def get(name: str, folder: Path | None = None) -> Profile:
    profile = find(name, folder)
    if profile is None:
        raise unknown_name("device profile", name, profiles(folder))
    return profile


def match_port(port_name: str, kind: str = "midi", folder: Path | None = None) -> Profile | None:
    """The first profile of ``kind`` whose port patterns match ``port_name``."""
    for profile in profiles(folder).values():
        if profile.kind == kind and profile.matches(port_name):
            return profile
    return None
