"""Headless capture: devices -> mapping engine -> face state -> frame hooks, paced to a frame rate.

``puppeteer record`` needs the live loop without drawing: open the input sources, drain their
queue once a frame, let the mapping engine write the face state and hand each frame to the hooks
(the take recorder). The loop never waits on a device; it only waits for the next frame to be
due (on an Event, so ``stop()`` from a signal handler or a test ends it at once).
"""

from __future__ import annotations

import threading
import time
from typing import Callable

from puppeteer.pipeline.frame import Frame
from puppeteer.inputs.events import EventQueue
from puppeteer.mapping.engine import MappingEngine


class Capture:
    """Runs the input-to-state half of the frame loop at ``fps`` for ``duration`` seconds (None: until stopped)."""

    def __init__(self, engine: MappingEngine, queue: EventQueue, hooks: list, fps: float = 60.0,
                 duration: float | None = None, on_second: Callable[[int, float], None] | None = None,
                 monotonic: Callable[[], float] = time.monotonic) -> None:
        self.engine, self.queue, self.hooks = engine, queue, hooks
        self.fps, self.duration, self.on_second = fps, duration, on_second
        self.frames = 0
        self._monotonic = monotonic
        self._stop = threading.Event()

    def stop(self) -> None:
        self._stop.set()

    def run(self) -> int:
        """Run until the duration is over or ``stop()``; returns the number of frames."""
        start = self._monotonic()
        next_report = 1.0
        while not self._stop.is_set():
            due = start + self.frames / self.fps
            delay = due - self._monotonic()
            if delay > 0 and self._stop.wait(delay):
                break
            now = self._monotonic()
            t = now - start
            if self.duration is not None and t > self.duration:
                break
            events = self.queue.drain()
            self.engine.step(events, now)
            frame = Frame(self.frames, t, self.engine.state, events, swap_time=now)
            for hook in self.hooks:
                hook.on_frame(frame)
            self.frames += 1
            if self.on_second is not None and t >= next_report:
                next_report = float(int(t) + 1)
                self.on_second(self.frames, t)
        return self.frames
