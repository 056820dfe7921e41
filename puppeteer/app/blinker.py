"""Blinks in the live app: on demand (the blink key, ``action = "blink"``) and, where the face
provides one, automatic (``puppeteer.face.blink.Blinker``: seeded, human intervals).

``BlinkSource`` is the state source for the ``blink`` control, which closes both lids. With a
``Blinker`` it asks that for the level at the loop's moment (``clock.now``, the monotonic scale
control events are stamped on, so a blink fired by a controller and one fired by a key share one
clock), passing on triggers and on/off switches. Without one it plays its own short envelope on
each trigger: 60 ms closing, 40 ms closed, 120 ms opening (a human blink lasts 100-300 ms).

Either way the blink is laid over whatever else drives ``blink`` (a mapping, a take, the panel)
by taking the larger of the two, and when it ends the control is back at that underlying value,
so a blink never leaves the lids where the envelope happened to stop.
"""

from __future__ import annotations

from puppeteer.face.controls import FaceState

ATTACK, HOLD, RELEASE = 0.06, 0.04, 0.12


def envelope(t: float, attack: float = ATTACK, hold: float = HOLD, release: float = RELEASE) -> float:
    """Lid closure 0..1 at ``t`` seconds after the blink started (0 before and after)."""
    if t < 0.0:
        return 0.0
    if t < attack:
        return t / attack
    if t < attack + hold:
        return 1.0
    if t < attack + hold + release:
        return 1.0 - (t - attack - hold) / release
    return 0.0


def face_blinker(seed: int, auto: bool, start: float):
    """The face's automatic Blinker if this checkout has one (``puppeteer.face.blink``), else None."""
    try:
        from puppeteer.face.blink import Blinker  # noqa: PLC0415 - the blink model only when blinking is on
    except ImportError:
        return None
    return Blinker(seed=seed, auto=auto, start=start)


class BlinkSource:
    """A StateSource for the ``blink`` control: triggered blinks, automatic ones with a blinker."""

    target = "blink"

    def __init__(self, blinker=None, clock=None) -> None:
        self.blinker = blinker
        self.clock = clock
        self._trigger = False
        self._auto: bool | None = None
        self._start: float | None = None
        self._base = 0.0
        self._written: float | None = None
        self.count = 0

    @property
    def automatic(self) -> bool:
        return bool(self.blinker is not None and self.blinker.auto)

    def trigger(self) -> None:
        self._trigger = True

    def set_auto(self, on: bool) -> bool:
        """Switch automatic blinking; False when there is no automatic blinker to switch."""
        if self.blinker is None:
            return False
        self._auto = bool(on)
        return True

    @property
    def active(self) -> bool:
        return self._start is not None or self._trigger

    def _level(self, time: float) -> float | None:
        """This frame's blink level, or None when no blink is under way."""
        if self.blinker is not None:
            now = self.clock.now if self.clock is not None else time
            if self._auto is not None:
                self.blinker.set_auto(self._auto, now)
                self._auto = None
            if self._trigger:
                self._trigger = False
                self.blinker.trigger(now)
            self.count = self.blinker.count
            level = self.blinker.level(now)
            return level if level > 0.0 else None
        if self._trigger:
            self._trigger = False
            self._start = time
            self.count += 1
        if self._start is None:
            return None
        if time - self._start >= ATTACK + HOLD + RELEASE:
            self._start = None
            return None
        return envelope(time - self._start)

    def apply(self, time: float, state: FaceState) -> None:
        if self.target not in state.space.index:
            return
        current = state.get(self.target)
        if self._written is None or abs(current - self._written) > 1e-12:
            self._base = current            # something else moved the control: that is the base
        level = self._level(time)
        if level is None:
            if self._written is not None:   # a blink just ended: back to the underlying value
                state.set(self.target, self._base)
            self._written = None
            return
        state.set(self.target, max(self._base, level))
        self._written = state.get(self.target)

    def close(self) -> None:
        pass
