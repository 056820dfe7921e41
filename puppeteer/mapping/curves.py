"""The static part of a transform: input range, dead zones, invert and a response curve.

A pot's 0..1 travel rarely maps straight onto a muscle: the first millimetres should do nothing
(dead zone), a cheap pot never quite reaches its ends (input range), a smile wants more
resolution near rest (gamma), a brow raise wants a soft start and a soft end (s-curve), and a
performer may want an arbitrary shape (a table of points). All of these are monotonic maps of
0..1 onto 0..1, so ``Shape`` also has an inverse, which feedback uses to put a motor fader or an
LED ring where the hand would have to be to produce the face's current value.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

CURVES = ("linear", "gamma", "s-curve", "table")


def _clip(x: float) -> float:
    return 0.0 if x < 0.0 else 1.0 if x > 1.0 else x


def gamma(x: float, g: float) -> float:
    """x**g: g > 1 gives resolution near 0, g < 1 near 1."""
    return x ** g


def s_curve(x: float, k: float) -> float:
    """x^k / (x^k + (1-x)^k): symmetric S through (0.5, 0.5); k = 1 is linear, larger is steeper."""
    if x <= 0.0 or x >= 1.0:
        return _clip(x)
    a, b = x ** k, (1.0 - x) ** k
    return a / (a + b)


def table(x: float, xs: list[float], ys: list[float]) -> float:
    """Piecewise-linear through the points (xs ascending)."""
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    i = bisect.bisect_right(xs, x) - 1
    t = (x - xs[i]) / (xs[i + 1] - xs[i])
    return ys[i] + t * (ys[i + 1] - ys[i])


def check_table(points) -> tuple[list[float], list[float]]:
    """Validate a curve table: at least two [x, y] pairs in 0..1, x strictly increasing."""
    if not isinstance(points, list) or len(points) < 2:
        raise ValueError("a curve table needs at least two [x, y] points")
    xs, ys = [], []
    for p in points:
        if not (isinstance(p, list) and len(p) == 2 and all(isinstance(v, (int, float)) for v in p)):
            raise ValueError(f"curve point {p!r} is not an [x, y] pair of numbers")
        if not (0.0 <= p[0] <= 1.0 and 0.0 <= p[1] <= 1.0):
            raise ValueError(f"curve point {p!r} is outside 0..1")
        xs.append(float(p[0]))
        ys.append(float(p[1]))
    if any(b <= a for a, b in zip(xs, xs[1:])):
        raise ValueError("curve table x values must increase strictly")
    return xs, ys


@dataclass(frozen=True)
class Shape:
    """input range -> dead zones -> invert -> curve, all on 0..1."""

    low: float = 0.0
    high: float = 1.0
    deadzone: float = 0.0
    center_deadzone: float = 0.0
    invert: bool = False
    curve: str = "linear"
    gamma: float = 2.0
    steepness: float = 2.0
    points: tuple[tuple[float, ...], tuple[float, ...]] = field(default=((0.0, 1.0), (0.0, 1.0)))
    _xs: list[float] = field(default_factory=list, init=False, repr=False, compare=False)
    _ys: list[float] = field(default_factory=list, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # the table's points as lists once, not per call (a frozen dataclass: set around it)
        object.__setattr__(self, "_xs", list(self.points[0]))
        object.__setattr__(self, "_ys", list(self.points[1]))

    def __call__(self, x: float) -> float:
        low = self.low
        span = self.high - low
        x = _clip((x - low) / span) if span else 0.0
        if self.deadzone > 0.0 or self.center_deadzone > 0.0:
            x = self._deadzones(x)
        if self.invert:
            x = 1.0 - x
        curve = self.curve
        if curve == "linear":
            return _clip(x)
        return _clip(self._curve(x))

    def _deadzones(self, x: float) -> float:
        d = self.deadzone
        if d > 0.0:
            x = _clip((x - d) / (1.0 - 2.0 * d))
        c = self.center_deadzone
        if c > 0.0:
            if abs(x - 0.5) <= c:
                return 0.5
            x = 0.5 * (x - c) / (0.5 - c) if x < 0.5 else 0.5 + 0.5 * (x - 0.5 - c) / (0.5 - c)
        return x

    def _curve(self, x: float) -> float:
        if self.curve == "gamma":
            return gamma(x, self.gamma)
        if self.curve == "s-curve":
            return s_curve(x, self.steepness)
        if self.curve == "table":
            return table(x, self._xs, self._ys)
        return x

    def inverse(self, y: float, iterations: int = 32) -> float:
        """An input x with shape(x) closest to y (bisection: every part is monotonic)."""
        y = _clip(y)
        lo, hi = 0.0, 1.0
        rising = self(1.0) >= self(0.0)
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            if (self(mid) < y) == rising:
                lo = mid
            else:
                hi = mid
        best = min((lo, 0.5 * (lo + hi), hi), key=lambda x: abs(self(x) - y))
        return best if math.isfinite(best) else 0.0
