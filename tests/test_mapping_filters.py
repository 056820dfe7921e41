"""Hysteresis, the one-euro filter and the slew limit, on a fake clock."""

import random
import statistics

import pytest

from puppeteer.mapping.filters import Hysteresis, OneEuro, Slew


def test_hysteresis_stops_flicker_between_two_values():
    band = 0.02
    h = Hysteresis(band)
    a, b = 64 / 127, 65 / 127                      # a pot resting between two MIDI values
    outputs = {h(v) for v in [a, b] * 50}
    assert outputs == {a}
    assert h(a + band * 1.5) == pytest.approx(a + band * 1.5)   # a real move passes
    assert h(1.0) == 1.0 and h(0.0) == 0.0                       # the ends always pass


def test_one_euro_smooths_a_noisy_resting_pot():
    rng = random.Random(1)
    f = OneEuro()
    rest = 0.5
    noisy = [rest + rng.choice((-1, 0, 1)) / 127 for _ in range(400)]
    out = [f(x, i / 100) for i, x in enumerate(noisy)]
    assert statistics.pstdev(out[100:]) < statistics.pstdev(noisy[100:]) / 3
    assert statistics.fmean(out[100:]) == pytest.approx(rest, abs=2 / 127)


def test_one_euro_follows_a_fast_move_with_little_lag_and_settles():
    f, slow = OneEuro(), OneEuro(beta=0.0)     # beta 0 is a plain low-pass at min_cutoff
    rate = 100
    ramp = [min(1.0, i / 20) for i in range(60)]   # 0 -> 1 in 0.2 s
    fast_out = [f(x, i / rate) for i, x in enumerate(ramp)]
    slow_out = [slow(x, i / rate) for i, x in enumerate(ramp)]
    at = 25  # 50 ms after the ramp ended
    assert 1.0 - fast_out[at] < (1.0 - slow_out[at]) / 2
    # held still, the filter keeps being evaluated each frame and reaches the goal
    t = len(ramp) / rate
    for i in range(200):
        v = f(1.0, t + i / 60)
    assert v == pytest.approx(1.0, abs=1e-3)


def test_one_euro_ignores_a_repeated_timestamp():
    f = OneEuro()
    f(0.0, 1.0)
    assert f(1.0, 1.0) == 0.0


def test_slew_limits_rate_and_reaches_the_goal():
    rate = 2.0
    s = Slew(rate)
    s(0.0, 0.0)
    dt = 0.1
    assert s(1.0, dt) == pytest.approx(rate * dt)
    assert s(1.0, 2 * dt) == pytest.approx(2 * rate * dt)
    assert s(1.0, 10.0) == 1.0
    assert s(0.0, 10.0 + dt) == pytest.approx(1.0 - rate * dt)
