"""The transport of a player: play, pause, seek, loop and speed as a clock over the take.

The position is a pure function of the loop's clock and the transport calls made so far: each
call re-anchors ``(clock, position)`` and the position runs on from there at ``speed`` while
playing. Given the same clock values and calls, playback visits the same take times, which is
what makes an export or a replay of a session deterministic.
"""

from __future__ import annotations

import math


class Transport:
    """Take time for loop-clock time ``now``; ``duration`` is the take's length in seconds."""

    MIN_SPEED, MAX_SPEED = -8.0, 8.0

    def __init__(self, duration: float, speed: float = 1.0, loop: bool = False, playing: bool = True,
                 start: float = 0.0) -> None:
        self.duration = max(0.0, float(duration))
        self.speed = self._check_speed(speed)
        self.loop = loop
        self.playing = playing
        self._anchor_clock: float | None = None
        self._anchor_pos = float(start)

    @classmethod
    def _check_speed(cls, speed: float) -> float:
        if not math.isfinite(speed) or not cls.MIN_SPEED <= speed <= cls.MAX_SPEED:
            from puppeteer.errors import UserError
            raise UserError(f"bad speed {speed!r}; valid: {cls.MIN_SPEED:g} to {cls.MAX_SPEED:g} (1 is real time)")
        return float(speed)

    def position(self, now: float) -> float:
        """The take time shown at loop time ``now`` (the first call anchors the clock)."""
        if self._anchor_clock is None:
            self._anchor_clock = now
        pos = self._anchor_pos
        if self.playing:
            pos += (now - self._anchor_clock) * self.speed
        return self._fold(pos)

    def _fold(self, pos: float) -> float:
        if self.duration <= 0.0:
            return 0.0
        if self.loop:
            return pos % self.duration if pos != self.duration else pos
        return min(self.duration, max(0.0, pos))

    def finished(self, now: float) -> bool:
        """True when playing forwards without looping and the end has been reached."""
        if self.loop or not self.playing:
            return False
        pos = self.position(now)
        return pos >= self.duration if self.speed > 0 else pos <= 0.0 and self.speed < 0

    def _anchor(self, now: float) -> None:
        self._anchor_pos = self.position(now)
        self._anchor_clock = now

    def play(self, now: float) -> None:
        self._anchor(now)
        if not self.loop and self.speed > 0 and self._anchor_pos >= self.duration:
            self._anchor_pos = 0.0  # play at the end starts over
        self.playing = True

    def pause(self, now: float) -> None:
        self._anchor(now)
        self.playing = False

    def toggle(self, now: float) -> None:
        (self.pause if self.playing else self.play)(now)

    def seek(self, pos: float, now: float) -> None:
        self._anchor(now)
        self._anchor_pos = self._fold(float(pos))

    def nudge(self, delta: float, now: float) -> None:
        """Seek relative to the current position (arrow keys)."""
        self.seek(self.position(now) + delta, now)

    def set_speed(self, speed: float, now: float) -> None:
        speed = self._check_speed(speed)
        self._anchor(now)
        self.speed = speed

    def set_loop(self, loop: bool, now: float) -> None:
        self._anchor(now)
        self.loop = loop
