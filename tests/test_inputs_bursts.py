"""A reader hands over one read's events as a burst: the same queue contents and accounting as
one ``put`` per event, and the same events for the same reports."""

from __future__ import annotations

from puppeteer.inputs.events import ControlEvent, EventQueue
from puppeteer.inputs.source import InputSource


def _event(device: str, n: int) -> ControlEvent:
    return ControlEvent(device, f"cc:1:{n}", n, n / 127.0, float(n))


def _one_by_one(maxlen: int, bursts: list[list[ControlEvent]]) -> EventQueue:
    queue = EventQueue(maxlen=maxlen)
    for burst in bursts:
        for ev in burst:
            queue.put(ev)
    return queue


def _as_bursts(maxlen: int, bursts: list[list[ControlEvent]]) -> EventQueue:
    queue = EventQueue(maxlen=maxlen)
    for burst in bursts:
        queue.put_many(burst)
    return queue


def test_a_burst_queues_and_drops_exactly_as_single_puts():
    bursts = [[_event("a", i) for i in range(3)], [], [_event("b", i) for i in range(7)],
              [_event("a", 9)], [_event("c", i) for i in range(12)]]
    for maxlen in (1, 4, 8, 64):
        one, many = _one_by_one(maxlen, bursts), _as_bursts(maxlen, bursts)
        assert many.peek() == one.peek()
        assert (many.accepted, many.dropped, many.dropped_by_device) == (one.accepted, one.dropped,
                                                                         one.dropped_by_device)
    small = _as_bursts(4, bursts)
    assert small.dropped["queue_full"] == 23 - 4 and small.dropped_by_device["c"] == 8


def test_a_reader_counts_every_event_of_a_burst_by_device():
    class Burst(InputSource):
        def __init__(self, queue: EventQueue) -> None:
            super().__init__("burst", queue)

        def _open(self) -> None:
            pass

        def _read(self, timeout: float):
            if self.events >= 6:
                self._stop.wait(timeout)
                return []
            self._notify()
            return (ev for ev in [_event("pad", 1), _event("pad", 2), _event("box", 3)])   # any iterable

    queue = EventQueue()
    with Burst(queue) as source:
        assert source.wait_until(lambda: source.events >= 6, 5.0)
    assert source.events == 6 and source.emitted == {"pad": 4, "box": 2}
    assert [ev.control for ev in queue.drain()] == ["cc:1:1", "cc:1:2", "cc:1:3"] * 2
