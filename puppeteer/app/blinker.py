"""A blink on demand (the blink key, or ``action = "blink"`` on a controller button).

The ``blink`` control closes both lids; a blink is a short envelope on it: 60 ms closing, 40 ms
closed, 120 ms opening (a typical human blink lasts 100-300 ms). The envelope is laid over
whatever else drives ``blink`` (a mapping, a take) by taking the larger of the two, and when it
ends the control is back at that underlying value, so a blink never leaves the lids where the
envelope happened to stop.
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


class BlinkTrigger:
    """A StateSource that plays one blink envelope on the ``blink`` control per ``trigger()``."""

    target = "blink"

    def __init__(self) -> None:
        self._pending = False
        self._start: float | None = None
        self._base = 0.0
        self._written: float | None = None
        self.count = 0

    def trigger(self) -> None:
        self._pending = True

    @property
    def active(self) -> bool:
        return self._start is not None or self._pending

    def apply(self, time: float, state: FaceState) -> None:
        if self.target not in state.space.index:
            return
        current = state.get(self.target)
        if self._written is None or abs(current - self._written) > 1e-12:
            self._base = current            # something else moved the control: that is the base
        if self._pending:
            self._pending = False
            self._start = time
            self.count += 1
        if self._start is None:
            self._written = None
            return
        t = time - self._start
        if t >= ATTACK + HOLD + RELEASE:
            self._start = None
            state.set(self.target, self._base)
            self._written = None
            return
        state.set(self.target, max(self._base, envelope(t)))
        self._written = state.get(self.target)

    def close(self) -> None:
        pass
