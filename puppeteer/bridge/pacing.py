"""At most N sends a second, on the frame loop's own clock (no timer, no thread)."""

from __future__ import annotations


class Pacing:
    """``due(t)``: True when a send at loop time ``t`` keeps the rate at most ``rate`` a second.

    ``rate`` None: every frame is due (one send per frame is the most there is). A frame counts
    as due when it is at least 1/rate after the last send, less a tenth of a frame's slack so a
    60 fps loop asked for 30 sends every second frame rather than drifting to every third.
    """

    def __init__(self, rate: float | None) -> None:
        self.period = 0.0 if rate is None else 1.0 / rate
        self._last: float | None = None

    def due(self, t: float) -> bool:
        if self._last is not None and t < self._last:      # the loop's clock restarted
            self._last = None
        if self._last is None or t - self._last >= self.period * 0.9:
            self._last = t
            return True
        return False
