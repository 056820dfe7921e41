"""HID pad profiles: friendly names, sticks, triggers and calibration for known pads.

A profile is a TOML file in ``devices/`` with ``kind = "hid"``, in the common profile format of
``devices/`` (top-level ``name``, ``title``, ``kind``, a ``[controls]`` table of
``name = { address = ..., type = ... }``). For a pad the address is the generic name the report
descriptor gives (``x``, ``rz``, ``button_2``, ``hat_up``) and the control name is what is printed
on the pad (``left_stick_x``, ``cross``, ``dpad_up``). HID keys: ``ids`` (``"054c:09cc"``, hex as
lsusb prints them), ``[sticks.<name>]`` (two axes that get a radial dead zone), ``triggers``
(axes read 0..1 from rest), ``invert`` (HID's Y grows downwards; profiles invert it so that up
is 1) and optional ``[calibration.<control>]``. A pad with no profile gets ``generic_profile``:
generic names, with (x, y) and (z, rz) as sticks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from puppeteer import configfile, resources
from puppeteer.inputs import profiles as common
from puppeteer.inputs.hid.shaping import AxisCalibration

DEFAULT_DEAD_ZONE = 0.08


@dataclass(frozen=True)
class Stick:
    x: str
    y: str
    dead_zone: float = DEFAULT_DEAD_ZONE


@dataclass
class PadProfile:
    """How to present one model of pad; see the module docstring."""

    name: str
    ids: tuple[tuple[int, int], ...] = ()
    names: dict[str, str] = field(default_factory=dict)
    sticks: list[Stick] = field(default_factory=list)
    triggers: list[str] = field(default_factory=list)
    invert: list[str] = field(default_factory=list)
    calibration: dict[str, AxisCalibration] = field(default_factory=dict)
    trigger_dead_zone: float = 0.02
    path: Path | None = None

    def matches(self, vendor_id: int, product_id: int) -> bool:
        return (vendor_id, product_id) in self.ids

    def friendly(self, generic: str) -> str:
        return self.names.get(generic, generic)


def generic_profile(name: str = "gamepad") -> PadProfile:
    """The profile of a pad nobody described: generic names, the two usual sticks."""
    return PadProfile(name, sticks=[Stick("x", "y"), Stick("z", "rz")])


def _calibration(table: configfile.Table) -> AxisCalibration:
    table.check_keys(("minimum", "maximum", "centre"), required=("minimum", "maximum"))
    low, high = table.number("minimum"), table.number("maximum")
    centre = table.number("centre", default=(low + high) / 2)
    if not low <= centre <= high or low == high:
        raise table.error(None, f"calibration.{table.keypath[-1]} must have minimum <= centre <= maximum, "
                                f"got {low}, {centre}, {high}")
    return AxisCalibration(low, centre, high)


def vid_pid(table: configfile.Table, key: str, text: str, what: str = "device id",
            example: str = "054c:09cc") -> tuple[int, int]:
    """A "VID:PID" string in hex as lsusb prints it."""
    vid, sep, pid = str(text).partition(":")
    try:
        if not sep:
            raise ValueError(text)
        return int(vid, 16), int(pid, 16)
    except ValueError:
        raise table.error(key, f"bad {what} {text!r}; expected VID:PID in hex like {example}") from None


def load_profile(path: Path) -> PadProfile | None:
    """Read one profile file; None when the file describes another kind of device."""
    doc = common.read_profile(path)
    base = common.parse_profile(path, doc)        # the common keys and controls, checked
    if base.kind != "hid":
        return None
    top = doc.root
    top.check_keys(common.COMMON + common.KIND_KEYS["hid"], required=("name", "ids", "controls"))
    sticks = []
    for _, s in top.table("sticks", {}).tables():
        s.check_keys(("x", "y", "dead_zone"), required=("x", "y"))
        sticks.append(Stick(s.string("x"), s.string("y"), s.number("dead_zone", 0.0, 1.0, DEFAULT_DEAD_ZONE)))
        if not sticks[-1].dead_zone < 1.0:
            raise s.error("dead_zone", f"stick dead_zone {sticks[-1].dead_zone} outside 0..1")
    names = {c.address: name for name, c in base.controls.items()}
    profile = PadProfile(
        name=base.name, ids=tuple(vid_pid(top, "ids", i) for i in top.strings("ids")),
        names=names, sticks=sticks, triggers=top.strings("triggers", []), invert=top.strings("invert", []),
        trigger_dead_zone=top.number("trigger_dead_zone", 0.0, 1.0, 0.02), path=path)
    profile.calibration = {name: _calibration(table) for name, table in top.table("calibration", {}).tables()}
    return profile


def load_profiles(folder: Path | None = None) -> list[PadProfile]:
    """Every HID profile in ``devices/`` (or ``folder``), sorted by file name."""
    folder = folder or resources.folder("devices")
    out = []
    for path in sorted(folder.glob("*.toml")):
        profile = load_profile(path)
        if profile is not None:
            out.append(profile)
    return out


def profile_for(vendor_id: int, product_id: int, profiles: list[PadProfile] | None = None,
                fallback_name: str = "gamepad") -> PadProfile:
    """The profile that fits a pad, or the generic one."""
    for profile in load_profiles() if profiles is None else profiles:
        if profile.matches(vendor_id, product_id):
            return profile
    return generic_profile(fallback_name)
