"""One pad's state: from report bytes to ControlEvents for the controls that changed.

Events name controls by their device address, the generic name the descriptor gives (``ry``,
``button_2``, ``hat_up``), like every other source; profiles give the friendly names
(``right_trigger``, ``cross``, ``dpad_up``) that mapping files use and ``name_of`` returns.

``PadModel`` joins the pieces: the descriptor (what is in a report), the decoder (raw
integers), the profile (names, sticks, triggers, inversion, calibration) and the shaping
functions (dead zones, 0..1). It keeps the last normalised value of every control, so a pad
streaming identical reports at 250 Hz costs the main loop nothing, and a report that cannot be
used changes nothing: the last good values hold.
"""

from __future__ import annotations

import time

from puppeteer.inputs.events import ControlEvent
from puppeteer.inputs.hid.decode import PadControl, ReportDecoder, pad_controls
from puppeteer.inputs.hid.descriptor import Descriptor, parse
from puppeteer.inputs.hid.profile import PadProfile, generic_profile
from puppeteer.inputs.hid.shaping import HAT_DIRECTIONS, AxisCalibration, hat_buttons, radial_dead_zone


class PadModel:
    """Decode and shape the reports of one pad; see the module docstring."""

    def __init__(self, device: str, descriptor: bytes | Descriptor,
                 profile: PadProfile | None = None) -> None:
        self.device = device
        self.descriptor = parse(descriptor) if isinstance(descriptor, (bytes, bytearray)) else descriptor
        self.profile = profile or generic_profile(device)
        generic = pad_controls(self.descriptor)
        self.controls: dict[str, PadControl] = {self.profile.friendly(c.name): c for c in generic}
        self.decoder = ReportDecoder(self.descriptor, generic)
        self._friendly = {c.name: self.profile.friendly(c.name) for c in generic}
        # events carry the device address (the generic name), as every source does; the
        # profile's friendly names are for mapping files, which the mapping layer resolves
        self._address = {friendly: generic for generic, friendly in self._friendly.items()}
        self.calibration: dict[str, AxisCalibration] = {
            name: self.profile.calibration.get(name, AxisCalibration.from_range(c.low, c.high))
            for name, c in self.controls.items() if c.kind == "axis"}
        self.sticks = [s for s in self.profile.sticks if s.x in self.calibration and s.y in self.calibration]
        self._hat_names = {self.profile.friendly(c.name): [self.profile.friendly(f"{c.name}_{d}")
                                                           for d in HAT_DIRECTIONS]
                           for c in generic if c.kind == "hat"}
        for c in generic:
            if c.kind == "hat":
                self._address.update({self.profile.friendly(f"{c.name}_{d}"): f"{c.name}_{d}"
                                      for d in HAT_DIRECTIONS})
        self.raw: dict[str, int] = {}
        self.values: dict[str, float] = {}
        self.last_outcome = ""     # of the last report fed: changed, unchanged, junk, ignored

    @property
    def bad(self):
        return self.decoder.bad

    def name_of(self, address: str) -> str:
        """The friendly name of an event's control (the address itself without a profile)."""
        return self._friendly.get(address) or self.profile.friendly(address)

    def names(self) -> list[str]:
        """Every control name this pad can send (hats as their four directions)."""
        out = []
        for name, c in self.controls.items():
            out.extend(self._hat_names[name] if c.kind == "hat" else [name])
        return out

    def set_centre(self) -> None:
        """Take the current raw stick and axis values as their rest positions."""
        for name, cal in self.calibration.items():
            if name in self.raw and name not in self.profile.triggers:
                cal.centre = min(max(float(self.raw[name]), cal.minimum), cal.maximum)

    def feed(self, report, timestamp: float | None = None) -> list[ControlEvent]:
        """Events for every control whose normalised value changed with this report."""
        junk = self.decoder.bad.total()
        raw = self.decoder.decode(report)
        if not raw:
            self.last_outcome = "junk" if self.decoder.bad.total() != junk else "ignored"
            return []
        now = time.monotonic() if timestamp is None else timestamp
        friendly = self._friendly
        named = {friendly[k]: v for k, v in raw.items()}
        self.raw.update(named)
        out = []
        values, address, device = self.values, self._address, self.device
        for name, kind, value, raw_value in self._shape(named):
            if values.get(name) != value:
                values[name] = value
                out.append(ControlEvent(device, address[name], float(raw_value), value, now,
                                        kind=kind, velocity=value if kind == "button" else 0.0))
        self.last_outcome = "changed" if out else "unchanged"
        return out

    def _shape(self, named: dict[str, int]) -> list[tuple[str, str, float, int]]:
        """(name, kind, normalised value, raw value) for every control in the report."""
        out: list[tuple[str, str, float, int]] = []
        signed: dict[str, float] = {}
        controls, profile, calibration = self.controls, self.profile, self.calibration
        triggers, invert = profile.triggers, profile.invert
        for name, raw in named.items():
            c = controls[name]
            kind = c.kind
            if kind == "button":
                out.append((name, "button", 1.0 if raw else 0.0, raw))
            elif kind == "hat":
                positions = c.high - c.low + 1
                pos = raw - c.low if raw >= c.low else -1
                for direction, on in zip(self._hat_names[name], hat_buttons(pos, positions)):
                    out.append((direction, "button", float(on), raw))
            elif name in triggers:
                v = calibration[name].unit(raw)
                v = 0.0 if v <= profile.trigger_dead_zone else v
                out.append((name, "axis", v, raw))
            else:
                s = calibration[name].signed(raw)
                signed[name] = -s if name in invert else s
        if signed:
            for stick in self.sticks:
                if stick.x in signed or stick.y in signed:
                    x = signed.get(stick.x)
                    x = self._signed_from_raw(stick.x) if x is None else x
                    y = signed.get(stick.y)
                    y = self._signed_from_raw(stick.y) if y is None else y
                    x, y = radial_dead_zone(x, y, stick.dead_zone)
                    signed[stick.x], signed[stick.y] = x, y
            last = self.raw
            for name, s in signed.items():
                out.append((name, "axis", 0.5 + 0.5 * s, named.get(name, last.get(name, 0))))
        return out

    def _signed_from_raw(self, name: str) -> float:
        """The signed position of a stick axis this report did not carry (from its last raw)."""
        if name not in self.raw:
            return 0.0
        s = self.calibration[name].signed(self.raw[name])
        return -s if name in self.profile.invert else s
