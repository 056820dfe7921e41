"""Control events and the queue that carries them from input threads to the main loop.

Adapters run on their own threads and put ControlEvents on an EventQueue; the main loop drains
the queue once per frame. The queue never blocks a producer: when it is full the oldest event is
dropped and counted, so a device flooding the line cannot stall a frame or grow memory.
"""

from __future__ import annotations

import threading
import time
from collections import Counter, deque
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class ControlEvent:
    """One change of one physical control.

    Attributes:
        device: the source's name (its profile name or port name), e.g. "nanoKONTROL2".
        control: the control's name in the device's vocabulary, e.g. "fader1", "cc:0:7", "left_stick_x".
        raw: the value as the device sent it (an int for MIDI data bytes, a float for axes).
        value: the value normalised to 0..1 (absolute controls) or to a signed step for
            relative controls (``relative`` true).
        timestamp: time.monotonic() when the adapter received it.
        kind: what sort of control: "cc", "note", "pitchbend", "aftertouch", "program", "nrpn",
            "rpn", "axis", "button", "hat", "slider", "osc".
        relative: true for endless encoders and other controls that send steps, not positions.
        velocity: for notes and buttons, the strike intensity in 0..1 (0 for a release).
    """

    device: str
    control: str
    raw: float
    value: float
    timestamp: float
    kind: str = "cc"
    relative: bool = False
    velocity: float = 0.0


class EventQueue:
    """Bounded, thread-safe, never-blocking queue of ControlEvents.

    ``put`` from any thread; ``drain`` from the main loop returns everything queued since the last
    drain, in arrival order. ``dropped`` counts events lost with the reason, so every event is
    accounted for: ``accepted == drained + len(queue) + dropped['queue_full']``;
    ``dropped_by_device`` splits the same losses by the ``device`` the events carried.
    """

    def __init__(self, maxlen: int = 65536) -> None:
        self._items: deque[ControlEvent] = deque()
        self._maxlen = maxlen
        self._lock = threading.Lock()
        self._ready = threading.Condition(self._lock)
        self.accepted = 0
        self.drained = 0
        self.dropped: Counter[str] = Counter()
        self.dropped_by_device: Counter[str] = Counter()

    def put(self, event: ControlEvent) -> None:
        with self._lock:
            if len(self._items) >= self._maxlen:
                lost = self._items.popleft()
                self.dropped["queue_full"] += 1
                self.dropped_by_device[lost.device] += 1
            self._items.append(event)
            self.accepted += 1
            self._ready.notify_all()

    def put_many(self, events: list[ControlEvent]) -> None:
        """Queue a burst of events in order under one lock and one wake-up (a reader hands over
        everything one read produced; the same accounting as that many ``put`` calls)."""
        if not events:
            return
        with self._lock:
            items = self._items
            items.extend(events)
            self.accepted += len(events)
            for _ in range(len(items) - self._maxlen):     # full: the oldest go, as with put
                lost = items.popleft()
                self.dropped["queue_full"] += 1
                self.dropped_by_device[lost.device] += 1
            self._ready.notify_all()

    def drain(self) -> list[ControlEvent]:
        with self._lock:
            out = list(self._items)
            self._items.clear()
            self.drained += len(out)
            return out

    def peek(self) -> list[ControlEvent]:
        """What is queued now, without taking it (accounting at the end of a run)."""
        with self._lock:
            return list(self._items)

    def wait(self, timeout: float) -> bool:
        """Block until at least one event is queued or ``timeout`` passes (tests, headless loops)."""
        deadline = time.monotonic() + timeout
        with self._lock:
            while not self._items:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self._ready.wait(remaining)
            return True

    def __len__(self) -> int:
        with self._lock:
            return len(self._items)
