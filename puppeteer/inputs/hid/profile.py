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

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from puppeteer import resources
from puppeteer.errors import UserError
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


def _calibration(path: Path, name: str, table: dict) -> AxisCalibration:
    try:
        low, high = float(table["minimum"]), float(table["maximum"])
        centre = float(table.get("centre", (low + high) / 2))
    except (KeyError, TypeError, ValueError):
        raise UserError(f"{path}: calibration.{name} needs numbers minimum, maximum "
                        f"(and optionally centre)") from None
    if not low <= centre <= high or low == high:
        raise UserError(f"{path}: calibration.{name} must have minimum <= centre <= maximum, "
                        f"got {low}, {centre}, {high}")
    return AxisCalibration(low, centre, high)


def _vid_pid(path: Path, text: str) -> tuple[int, int]:
    vid, _, pid = str(text).partition(":")
    try:
        return int(vid, 16), int(pid, 16)
    except ValueError:
        raise UserError(f"{path}: bad device id {text!r}; expected VID:PID in hex like 054c:09cc") from None


def load_profile(path: Path) -> PadProfile | None:
    """Read one profile file; None when the file describes another kind of device."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: {exc}") from None
    if data.get("kind") != "hid":
        return None
    try:
        sticks = [Stick(s["x"], s["y"], float(s.get("dead_zone", DEFAULT_DEAD_ZONE)))
                  for s in data.get("sticks", {}).values()]
        names = {str(spec["address"]): str(control) for control, spec in data["controls"].items()}
        profile = PadProfile(
            name=str(data["name"]), ids=tuple(_vid_pid(path, i) for i in data["ids"]),
            names=names, sticks=sticks, triggers=[str(t) for t in data.get("triggers", [])],
            invert=[str(t) for t in data.get("invert", [])],
            trigger_dead_zone=float(data.get("trigger_dead_zone", 0.02)), path=path)
    except (KeyError, TypeError, ValueError) as exc:
        raise UserError(f"{path}: bad or missing HID profile entry {exc}; a HID profile needs "
                        f"name, ids and [controls] of name = {{ address = ..., type = ... }}") from None
    for s in sticks:
        if not 0.0 <= s.dead_zone < 1.0:
            raise UserError(f"{path}: stick dead_zone {s.dead_zone} outside 0..1")
    profile.calibration = {name: _calibration(path, name, table)
                           for name, table in data.get("calibration", {}).items()}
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
