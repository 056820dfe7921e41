"""Latency statistics: event timestamp to swap, frame intervals, percentiles as numpy's."""

import numpy as np
import pytest

from puppeteer.pipeline.frame import Frame
from puppeteer.app.stats import LatencyStats, Ring
from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import ControlEvent


def ev(t):
    return ControlEvent("d", "cc:1:1", 0, 0.0, t)


def test_ring_keeps_the_newest_in_order():
    r = Ring(4)
    for i in range(10):
        r.add(float(i))
    assert sorted(r.values()) == [6.0, 7.0, 8.0, 9.0]
    assert list(r.last(3)) == [7.0, 8.0, 9.0]
    assert list(r.last(4)) == [6.0, 7.0, 8.0, 9.0]
    assert len(r) == 4


def test_ring_extend_equals_adding_one_by_one():
    rng = np.random.default_rng(8)
    for size in (1, 4, 7):
        one, many = Ring(size), Ring(size)
        for n in (0, 1, 3, size, size + 2, 3 * size + 1, 2):
            values = rng.uniform(-1.0, 1.0, n)
            for v in values:
                one.add(float(v))
            many.extend(values)
            assert many.count == one.count and np.array_equal(many.data, one.data)
            assert list(many.last(size)) == list(one.last(size))


def test_latency_and_frame_time_from_frames(space):
    rng = np.random.default_rng(3)
    state = FaceState(space)
    stats = LatencyStats(warmup=1)
    swap = 10.0
    expected_lat, expected_ft = [], []
    for i in range(200):
        step = rng.uniform(0.004, 0.012)
        swap += step
        stamps = swap - rng.uniform(0.0, 0.02, rng.integers(0, 4))
        if i >= 1:                        # frame 0 is the warm-up
            expected_lat += list(swap - stamps)
            expected_ft.append(step)
        stats.on_frame(Frame(i, swap, state, [ev(t) for t in stamps], swap))
    s = stats.summary()
    assert s.latency_events == len(expected_lat)
    assert s.latency_median_ms == pytest.approx(np.median(expected_lat) * 1000)
    assert s.latency_p99_ms == pytest.approx(np.percentile(expected_lat, 99) * 1000)
    assert s.frame_median_ms == pytest.approx(np.median(expected_ft) * 1000)
    assert s.fps == pytest.approx(len(expected_ft) / sum(expected_ft))
    assert "p99" in "\n".join(s.lines())
    assert stats.recent_latency_ms(50) == pytest.approx(np.median(expected_lat[-50:]) * 1000)


def test_frames_without_swap_time_are_ignored(space):
    stats = LatencyStats()
    stats.on_frame(Frame(0, 0.0, FaceState(space), [ev(0.0)], None))
    assert stats.frames == 0 and stats.summary().latency_events == 0
    assert "no input events" in stats.summary().lines()[1]


def test_phases_and_recent_frame_time():
    stats = LatencyStats()
    for v in (0.001, 0.003, 0.002):
        stats.add_phase("solve", v)
    assert stats.summary().phases_ms["solve"] == pytest.approx(2.0)
    assert stats.recent_frame_ms() == 0.0


def test_latency_splits_into_queue_frame_and_present(space):
    state = FaceState(space)
    stats = LatencyStats()
    for i in range(20):
        start = 1.0 + i * 0.02
        events = [ev(start - 0.004), ev(start - 0.010)]       # waited 4 and 10 ms for the frame
        stats.on_frame(Frame(i, start, state, events, start + 0.015, drain_time=start,
                             present_time=start + 0.012))
    s = stats.summary()
    assert s.queue_median_ms == pytest.approx(7.0)
    assert s.frame_work_median_ms == pytest.approx(12.0)
    assert s.present_median_ms == pytest.approx(3.0)
    assert s.latency_median_ms == pytest.approx(s.queue_median_ms + 15.0)
    assert "queue" in "\n".join(s.lines())


def test_summary_as_json_has_the_same_keys_everywhere(space):
    import json
    stats = LatencyStats()
    stats.add_phase("solve", 0.002)
    stats.on_frame(Frame(0, 0.0, FaceState(space), [ev(0.0)], 0.02, 0.005, 0.015))
    stats.on_frame(Frame(1, 0.0, FaceState(space), [], 0.04, 0.025, 0.035))
    d = json.loads(json.dumps(stats.summary().as_dict()))
    assert set(d) == {"frames", "seconds", "fps", "frame_ms", "latency_ms", "latency_parts_ms",
                      "phases_ms", "scale"}
    assert set(d["latency_parts_ms"]) == {"queue_median", "queue_p99", "frame_median", "present_median"}
    assert d["phases_ms"]["solve"] == 2.0 and d["frame_ms"]["median"] == pytest.approx(20.0)
