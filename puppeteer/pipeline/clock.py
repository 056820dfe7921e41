"""Clocks for the frame loop: what time a frame shows, and whether the loop waits for it.

Live performance, playback, export and record run the one frame loop (``loop.py``), which poses
and draws every frame through the one frame composer (``compose.py``); what tells them apart is
what is plugged in: the surface (window, offscreen, none for record), the sources and hooks, and
the clock (moderngl-window's timers):

- ``WallClock``: live and record. A frame shows the moment it is drawn (``time.monotonic``, the clock the
  input adapters stamp events with, so mapping envelopes and smoothing line up with events).
  With ``fps`` set it paces the loop (offscreen streaming, a server without vsync): it sleeps
  until the next frame is due *before* the frame drains its events, so events are read as late
  as possible and the pacing adds no latency of its own.
- ``FixedClock``: export and deterministic playback. Frame i shows ``i / fps`` seconds exactly,
  however long drawing takes, and it never sleeps.

Both give ``tick()`` -> the frame's time in seconds since ``start()``, and ``now`` the same
moment on the monotonic scale the mapping engine expects.
"""

from __future__ import annotations

import time

from puppeteer.pipeline.types import Clock

__all__ = ["Clock", "FixedClock", "WallClock"]


class WallClock:
    """Real time; optionally paced to ``fps`` frames per second (None: as fast as drawn).

    ``catch_up``: frame i is due at ``i / fps`` after ``start()`` however late the frames before
    it were, so a run has ``fps`` frames a second on average (``record``: a take's frame count is
    its length); by default a late frame makes the next ones late too (live: no bursts)."""

    def __init__(self, fps: float | None = None, sleep=time.sleep, monotonic=time.monotonic,
                 catch_up: bool = False) -> None:
        if fps is not None and not fps > 0:
            raise ValueError(f"fps must be positive, got {fps!r}")
        self.fps = fps
        self.catch_up = catch_up
        self._frames = 0
        self._sleep, self._monotonic = sleep, monotonic
        self.origin = monotonic()
        self._now = self.origin
        self._due = self.origin

    def start(self) -> None:
        self.origin = self._now = self._due = self._monotonic()
        self._frames = 0

    def tick(self) -> float:
        if self.fps:
            wait = self._due - self._monotonic()
            if wait > 0:
                self._sleep(wait)
            self._frames += 1
            if self.catch_up:
                self._due = self.origin + self._frames / self.fps
            else:
                # The next frame is due one interval after this one starts: a late frame does
                # not make the next ones early (no catch-up bursts).
                self._due = max(self._due, self._monotonic()) + 1.0 / self.fps
        self._now = self._monotonic()
        return self._now - self.origin

    @property
    def now(self) -> float:
        return self._now


class FixedClock:
    """Frame i at exactly i / fps seconds; never waits (export, playback to files, tests)."""

    def __init__(self, fps: float = 60.0, origin: float | None = None) -> None:
        if not fps > 0:
            raise ValueError(f"fps must be positive, got {fps!r}")
        self.fps = float(fps)
        self.origin = time.monotonic() if origin is None else float(origin)
        self.index = -1

    def start(self) -> None:
        self.index = -1

    def tick(self) -> float:
        self.index += 1
        return self.index / self.fps

    @property
    def now(self) -> float:
        return self.origin + max(self.index, 0) / self.fps
