"""Render scale: the face drawn at a fraction of the frame's size and brought up to it.

On a software rasteriser (llvmpipe) the face's cost is per pixel, so a 0.75 scale draws 56 % of
the pixels. What is drawn over the face (the overlay, the panel) is drawn after the upscale at
the frame's own size, so text stays sharp, as in games. ``DynamicScale`` picks the scale frame
by frame from the measured frame times so that a show holds its frame rate on a loaded machine
and returns to full resolution when there is room.

Scales are quantised to ``STEP`` (eighths): each distinct scale owns its own offscreen buffers,
so a handful of sizes is allocated once and reused instead of a new size every frame.
"""

from __future__ import annotations

import math
from collections import deque

from puppeteer.errors import UserError

MIN_SCALE = 0.25
STEP = 0.125
AUTO = "auto"


def parse_scale(value) -> float | str:
    """A render scale from a show file or ``--scale``: a number in 0.25..1, or "auto"."""
    if isinstance(value, str):
        text = value.strip().lower()
        if text == AUTO:
            return AUTO
        try:
            value = float(text)
        except ValueError:
            raise UserError(f"bad render scale {value!r}; expected a number in {MIN_SCALE:g}..1 "
                            f"or \"{AUTO}\" (dynamic resolution)") from None
    if isinstance(value, bool) or not MIN_SCALE <= float(value) <= 1.0:
        raise UserError(f"render scale {value} is out of range {MIN_SCALE:g}..1 (or \"{AUTO}\")")
    return float(value)


def quantise(scale: float) -> float:
    """``scale`` on the grid of STEP, within MIN_SCALE..1."""
    return min(1.0, max(MIN_SCALE, round(scale / STEP) * STEP))


def scaled_size(size: tuple[int, int], scale: float) -> tuple[int, int]:
    """The pixel size drawn at ``scale`` of ``size`` (at least 1x1)."""
    return max(1, round(size[0] * scale)), max(1, round(size[1] * scale))


class DynamicScale:
    """Chooses the render scale from frame times, to hold ``fps`` frames per second.

    ``observe(swap_time)`` is called once per frame with the time of its swap (any monotonic
    clock in seconds); it returns the scale for the next frame. The rule, as games use it:
    the median of the last ``window`` frame intervals over the frame budget says how far off
    the frame is; since the face's cost goes with its pixels (scale squared), the scale that
    would fit is ``scale * sqrt(budget / median)``. Over the budget it goes down at least one
    STEP (straight to the fitting scale when that is further); it goes up one STEP, and only
    when the median is under ``headroom`` of the budget (so it does not flicker between two), and after a change it waits ``window`` frames so that the new
    scale's own frames are what it judges.
    """

    def __init__(self, fps: float = 60.0, window: int = 15, headroom: float = 0.8,
                 low: float = 0.5, high: float = 1.0, start: float = 1.0) -> None:
        if fps <= 0:
            raise ValueError("fps must be positive")
        self.budget = 1.0 / fps
        self.window = int(window)
        self.headroom = float(headroom)
        self.low, self.high = quantise(low), quantise(high)
        self.scale = min(self.high, max(self.low, quantise(start)))
        self._intervals: deque[float] = deque(maxlen=self.window)
        self._last: float | None = None
        self.changes = 0

    def observe(self, swap_time: float) -> float:
        if self._last is not None:
            self._intervals.append(swap_time - self._last)
        self._last = swap_time
        if len(self._intervals) < self.window:
            return self.scale
        median = sorted(self._intervals)[len(self._intervals) // 2]
        fit = self.scale * math.sqrt(self.budget / max(median, 1e-6))
        if median > self.budget:
            target = max(self.low, min(self.scale - STEP, quantise(fit)))
        elif median < self.headroom * self.budget:
            target = min(self.high, self.scale + STEP)
        else:
            target = self.scale
        if target != self.scale:
            self.scale = target
            self.changes += 1
            self._intervals.clear()
        return self.scale
