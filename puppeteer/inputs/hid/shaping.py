"""From raw pad values to normalised ones: calibration, radial dead zone, triggers, hats.

Why radial: a per-axis (square) dead zone snaps a stick to the axes near the centre, so a
diagonal push reads as straight up first; a radial one treats the stick as the 2-D thing it is
and keeps directions. Values just outside the dead zone are rescaled so the output still
starts at 0 and reaches 1, with no jump at the edge.

Normalised values (``ControlEvent.value``): sticks and plain axes 0..1 with 0.5 at the
calibrated centre; triggers 0..1 from rest to fully pressed; buttons and hat directions 0 or 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: hat switch position (0 = north, clockwise, eight positions) -> (up, right, down, left)
_HAT8 = [(1, 0, 0, 0), (1, 1, 0, 0), (0, 1, 0, 0), (0, 1, 1, 0),
         (0, 0, 1, 0), (0, 0, 1, 1), (0, 0, 0, 1), (1, 0, 0, 1)]
HAT_DIRECTIONS = ("up", "right", "down", "left")


@dataclass
class AxisCalibration:
    """Where an axis rests and how far it goes, in the device's raw units."""

    minimum: float
    centre: float
    maximum: float

    @classmethod
    def from_range(cls, low: int, high: int) -> "AxisCalibration":
        """The default for a logical range: the rest value is the upper middle (128 in 0..255,
        0 in -32768..32767), which is where pads report a centred stick."""
        return cls(low, (low + high + 1) // 2, high)

    def signed(self, raw: float) -> float:
        """-1..1 with 0 at the centre (each side scaled on its own, for off-centre sticks)."""
        if raw >= self.centre:
            span = self.maximum - self.centre
        else:
            span = self.centre - self.minimum
        if span <= 0:
            return 0.0
        return max(-1.0, min(1.0, (raw - self.centre) / span))

    def unit(self, raw: float) -> float:
        """0..1 from minimum to maximum (triggers)."""
        span = self.maximum - self.minimum
        if span == 0:
            return 0.0
        return max(0.0, min(1.0, (raw - self.minimum) / span))


class CalibrationCapture:
    """Learn an axis's real range while the performer moves it.

    Start with the stick at rest (that value becomes the centre), then ``observe`` every raw
    value while the stick is circled and the triggers pressed; ``result`` gives the calibration.
    """

    def __init__(self, rest: float) -> None:
        self.centre = rest
        self.low = self.high = rest

    def observe(self, raw: float) -> None:
        self.low = min(self.low, raw)
        self.high = max(self.high, raw)

    def result(self) -> AxisCalibration:
        return AxisCalibration(self.low, self.centre, self.high)


def radial_dead_zone(x: float, y: float, dead_zone: float, outer: float = 1.0) -> tuple[float, float]:
    """Apply a radial dead zone to a stick position in -1..1 and rescale the rest.

    Inside ``dead_zone`` (a radius, 0..1) the stick reads exactly (0, 0); from there to
    ``outer`` the magnitude is rescaled to 0..1 and the direction is kept; beyond ``outer`` it
    is 1.
    """
    r = math.hypot(x, y)
    if r <= dead_zone or r == 0.0:
        return 0.0, 0.0
    span = max(outer - dead_zone, 1e-9)
    scaled = min(1.0, (r - dead_zone) / span)
    return x / r * scaled, y / r * scaled


def hat_buttons(position: int, positions: int = 8) -> tuple[int, int, int, int]:
    """(up, right, down, left) for a hat position; anything outside 0..positions-1 is rest."""
    if positions == 4 and 0 <= position < 4:
        return _HAT8[position * 2]
    if 0 <= position < 8 and positions == 8:
        return _HAT8[position]
    return (0, 0, 0, 0)
