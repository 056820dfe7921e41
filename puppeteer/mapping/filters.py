"""Filters for noisy controls: hysteresis (jitter band), the one-euro filter, and a slew limit.

- Hysteresis: a cheap pot resting between two MIDI values flickers between them; the output
  only follows when the input moves further than ``band`` from the last value it accepted. The
  ends (0 and 1) always pass, so the full range stays reachable.
- One-euro filter (Casiez, Roussel and Vogel, CHI 2012): a low-pass whose cutoff rises with the
  speed of the signal, so a resting pot is smoothed hard (no jitter) and a fast move follows with
  little lag. It is evaluated every frame with the latest goal, not only when an event arrives,
  so the output settles on the final value after the hand stops.
- Slew limit: the output moves towards its goal at most ``rate`` units per second (a button that
  snaps a muscle to 1 then eases it instead of popping).

All work on plain floats and explicit monotonic times, so tests drive them with a fake clock.
"""

from __future__ import annotations

import math


class Hysteresis:
    """Dead band around the last accepted value."""

    def __init__(self, band: float) -> None:
        self.band = band
        self.held: float | None = None

    def __call__(self, x: float) -> float:
        if not math.isfinite(x):
            return self.held if self.held is not None else 0.0   # never hold NaN
        if self.held is None or x <= 0.0 or x >= 1.0 or abs(x - self.held) >= self.band:
            self.held = x
        return self.held

    def reset(self) -> None:
        self.held = None


def _alpha(dt: float, cutoff: float) -> float:
    tau = 1.0 / (2.0 * math.pi * cutoff)
    return 1.0 / (1.0 + tau / dt)


class OneEuro:
    """Speed-adaptive low-pass. Units: the signal's (0..1 here) and seconds.

    ``min_cutoff`` (Hz) sets the smoothing at rest, ``beta`` how fast the cutoff rises with speed
    (per unit/s), ``d_cutoff`` (Hz) the low-pass on the speed estimate itself.
    """

    def __init__(self, min_cutoff: float = 1.5, beta: float = 10.0, d_cutoff: float = 1.0) -> None:
        self.min_cutoff, self.beta, self.d_cutoff = min_cutoff, beta, d_cutoff
        self.value: float | None = None
        self._speed = 0.0
        self._t = 0.0

    def __call__(self, x: float, now: float) -> float:
        if not (math.isfinite(x) and math.isfinite(now)):
            return self.value if self.value is not None else 0.0   # never hold NaN
        if self.value is None:
            self.value, self._t = x, now
            return x
        dt = now - self._t
        if dt <= 0.0:
            return self.value
        speed = (x - self.value) / dt
        self._speed += _alpha(dt, self.d_cutoff) * (speed - self._speed)
        cutoff = self.min_cutoff + self.beta * abs(self._speed)
        self.value += _alpha(dt, cutoff) * (x - self.value)
        self._t = now
        return self.value

    def reset(self, x: float | None = None, now: float = 0.0) -> None:
        self.value, self._speed, self._t = x, 0.0, now


class Slew:
    """Rate limit towards a goal: at most ``rate`` units per second."""

    def __init__(self, rate: float) -> None:
        self.rate = rate
        self.value: float | None = None
        self._t = 0.0

    def __call__(self, goal: float, now: float) -> float:
        if not (math.isfinite(goal) and math.isfinite(now)):
            return self.value if self.value is not None else 0.0   # never hold NaN
        if self.value is None:
            self.value, self._t = goal, now
            return goal
        dt = max(0.0, now - self._t)
        self._t = now
        step = self.rate * dt
        delta = goal - self.value
        self.value = goal if abs(delta) <= step else self.value + math.copysign(step, delta)
        return self.value

    def reset(self, x: float | None = None, now: float = 0.0) -> None:
        self.value, self._t = x, now
