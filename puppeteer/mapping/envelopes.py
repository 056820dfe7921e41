"""Buttons, pads and notes: momentary, toggle, and triggered attack/hold/release envelopes.

A pad that fires 'surprise' should not snap the face to surprise and back: a trigger starts an
envelope that rises over ``attack`` seconds to a peak (the note velocity, when the mapping is
velocity-sensitive), stays for ``hold`` seconds and falls over ``release`` seconds. A new strike
restarts it from its current level, so rapid hits do not click. Momentary follows the button
(pressed = intensity, released = 0); toggle flips on each press.
"""

from __future__ import annotations

MODES = ("momentary", "toggle", "trigger")


class Envelope:
    """Attack/hold/release on a clock given by the caller."""

    def __init__(self, attack: float = 0.05, hold: float = 0.15, release: float = 0.4) -> None:
        self.attack, self.hold, self.release = max(0.0, attack), max(0.0, hold), max(0.0, release)
        self.peak = 0.0
        self._start: float | None = None   # time of the strike
        self._from = 0.0     # level when struck

    def strike(self, peak: float, now: float) -> None:
        self._from = self.level(now)
        self.peak = peak
        self._start = now

    def active(self, now: float) -> bool:
        return self._start is not None and now - self._start < self.attack + self.hold + self.release

    def level(self, now: float) -> float:
        if self._start is None:
            return 0.0
        t = now - self._start
        if t < 0.0:
            return self._from
        if t < self.attack:
            return self._from + (self.peak - self._from) * (t / self.attack)
        t -= self.attack
        if t < self.hold:
            return self.peak
        t -= self.hold
        if t < self.release:
            return self.peak * (1.0 - t / self.release)
        return 0.0


class Button:
    """Turns press/release into a goal value; ``update(now)`` gives the value over time."""

    def __init__(self, mode: str, envelope: Envelope | None = None) -> None:
        if mode not in MODES:
            raise ValueError(f"unknown button mode {mode!r}; valid: {', '.join(MODES)}")
        self.mode = mode
        self.envelope = envelope or Envelope()
        self.pressed = False
        self.value = 0.0

    def press(self, intensity: float, now: float) -> None:
        self.pressed = True
        if self.mode == "momentary":
            self.value = intensity
        elif self.mode == "toggle":
            self.value = 0.0 if self.value > 0.0 else intensity
        else:
            self.envelope.strike(intensity, now)

    def release(self, now: float) -> None:
        self.pressed = False
        if self.mode == "momentary":
            self.value = 0.0

    def update(self, now: float) -> float:
        if self.mode == "trigger":
            self.value = self.envelope.level(now)
        return self.value

    def animating(self, now: float) -> bool:
        return self.mode == "trigger" and self.envelope.active(now)
