"""Headless capture: devices -> mapping engine -> face state -> frame hooks, paced to a frame rate.

``puppeteer record`` is the frame loop (``pipeline/loop.py``) without a surface: it drains the
input sources' queue once a frame, lets the mapping engine write the face state and hands each
frame to the hooks (the take recorder); nothing is posed or drawn. The clock is the live one
(``WallClock`` paced to ``fps``, catching up after a late frame so that a take has ``fps``
frames a second), waiting on an Event so that ``stop()`` from a signal handler or
a test ends the wait at once. The loop never waits on a device.
"""

from __future__ import annotations

import threading
import time
from typing import Callable

from puppeteer.inputs.events import EventQueue
from puppeteer.mapping.engine import MappingEngine
from puppeteer.pipeline.clock import WallClock
from puppeteer.pipeline.loop import FrameLoop


class Capture:
    """Runs the input-to-state half of the frame loop at ``fps`` for ``duration`` seconds (None: until stopped).

    Frame i is due at ``i / fps``; frames due after ``duration`` are not run."""

    def __init__(self, engine: MappingEngine, queue: EventQueue, hooks: list, fps: float = 60.0,
                 duration: float | None = None, on_second: Callable[[int, float], None] | None = None,
                 monotonic: Callable[[], float] = time.monotonic) -> None:
        self._stop = threading.Event()
        self.fps, self.duration, self.on_second = fps, duration, on_second
        self.loop = FrameLoop(None, None, engine.state, engine, queue,
                              WallClock(fps, sleep=self._stop.wait, monotonic=monotonic,
                                                        catch_up=True))
        self.loop.hooks.extend(hooks)
        self.loop.on_error = self._fail

    @staticmethod
    def _fail(where: str, exc: Exception) -> None:
        raise exc          # no show to keep going: a failing recorder ends the recording with its error

    @property
    def frames(self) -> int:
        return self.loop.index

    def stop(self) -> None:
        self._stop.set()

    def _over(self) -> bool:
        return self._stop.is_set() or (self.duration is not None and self.loop.index / self.fps > self.duration)

    def run(self) -> int:
        """Run until the duration is over or ``stop()``; returns the number of frames."""
        next_report = 1.0
        while not self._over():
            frame = self.loop.step()
            if self.on_second is not None and frame.time >= next_report:
                next_report = float(int(frame.time) + 1)
                self.on_second(self.loop.index, frame.time)
        return self.loop.index
