"""Clocks: a paced wall clock waits before the frame (never catching up in bursts); a fixed
clock steps exactly and never waits."""

import pytest

from puppeteer.pipeline.clock import FixedClock, WallClock


class FakeTime:
    def __init__(self) -> None:
        self.t = 100.0
        self.slept = []

    def monotonic(self) -> float:
        return self.t

    def sleep(self, s: float) -> None:
        self.slept.append(s)
        self.t += s


def test_paced_wall_clock_spaces_frames_by_the_interval():
    ft = FakeTime()
    clock = WallClock(fps=50, sleep=ft.sleep, monotonic=ft.monotonic)
    clock.start()
    times = []
    for work in (0.001, 0.005, 0.012, 0.0):
        times.append(clock.tick())
        ft.t += work                      # the frame's work
    steps = [b - a for a, b in zip(times, times[1:])]
    assert steps == pytest.approx([1 / 50] * 3)
    assert clock.now == pytest.approx(ft.t)


def test_late_frame_does_not_cause_a_burst():
    ft = FakeTime()
    clock = WallClock(fps=100, sleep=ft.sleep, monotonic=ft.monotonic)
    clock.start()
    clock.tick()
    ft.t += 0.05                          # a frame five intervals late
    late = clock.tick()
    after = clock.tick()
    assert after - late == pytest.approx(0.01)   # the next frame is a full interval later


def test_a_catching_up_clock_keeps_the_frame_rate_after_a_late_frame():
    ft = FakeTime()
    clock = WallClock(fps=100, sleep=ft.sleep, monotonic=ft.monotonic, catch_up=True)
    clock.start()
    times = [clock.tick()]
    ft.t += 0.05                          # a frame five intervals late: the next ones come at once
    times += [clock.tick() for _ in range(6)]
    assert times[1] == pytest.approx(0.05) and times[5] == pytest.approx(0.05)
    assert times[6] == pytest.approx(0.06)    # then on the grid again: frame i at i / fps


def test_unpaced_wall_clock_never_sleeps():
    ft = FakeTime()
    clock = WallClock(None, sleep=ft.sleep, monotonic=ft.monotonic)
    clock.start()
    for _ in range(5):
        clock.tick()
        ft.t += 0.003
    assert ft.slept == []


def test_fixed_clock_is_exact_and_independent_of_work():
    clock = FixedClock(fps=30, origin=10.0)
    clock.start()
    times = [clock.tick() for _ in range(4)]
    assert times == [i / 30 for i in range(4)]
    assert clock.now == pytest.approx(10.0 + 3 / 30)
    clock.start()
    assert clock.tick() == 0.0


@pytest.mark.parametrize("bad", [0, -1, float("nan")])
def test_clocks_refuse_non_positive_rates(bad):
    with pytest.raises(ValueError):
        WallClock(bad)
    with pytest.raises(ValueError):
        FixedClock(bad)
