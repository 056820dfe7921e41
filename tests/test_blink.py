"""The automatic blink: natural rate and durations, seeded, switchable and triggerable.

Times are fed to the blinker; nothing sleeps.
"""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.face.blink import Blinker, load_timing
from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import ControlEvent


def sample(blinker, times):
    return np.array([blinker.level(t) for t in times])


def phases(levels, dt):
    """(closing, opening) durations of each complete blink in a sampled signal, seconds."""
    closing, opening = [], []
    start = shut_from = None
    for i in range(1, len(levels)):
        a, b = levels[i - 1], levels[i]
        if a == 0.0 and b > 0.0:
            start = i - 1
        if start is not None and a < 1.0 and b == 1.0:
            closing.append((i - start) * dt)
        if start is not None and a == 1.0 and b < 1.0:
            shut_from = i - 1
        if shut_from is not None and a > 0.0 and b == 0.0:
            opening.append((i - shut_from) * dt)
            start = shut_from = None
    return np.array(closing), np.array(opening)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_rate_is_15_to_20_a_minute_with_varied_intervals(seed):
    b = Blinker(seed=seed)
    dt = 0.05                                                  # every blink lasts > 0.25 s
    levels = sample(b, np.arange(0.0, 1800.0, dt))
    starts = np.flatnonzero((levels[1:] > 0.0) & (levels[:-1] == 0.0)) * dt
    rate = len(starts) / 30.0
    assert 15.0 <= rate <= 20.0
    intervals = np.diff(starts)
    assert intervals.min() >= 0.8 - dt
    assert 0.4 < intervals.std() / intervals.mean() < 1.0     # irregular, not a metronome


def test_closing_and_opening_durations():
    dt = 0.001
    levels = sample(Blinker(seed=5), np.arange(0.0, 150.0, dt))
    closing, opening = phases(levels, dt)
    assert len(closing) > 30 and len(opening) == len(closing)
    assert 0.100 - 2 * dt <= closing.min() and closing.max() <= 0.150 + 2 * dt
    assert 0.150 - 2 * dt <= opening.min() and opening.max() <= 0.250 + 2 * dt
    assert closing.mean() < opening.mean()                    # the lid opens more slowly
    assert np.all((levels >= 0.0) & (levels <= 1.0))


def test_same_seed_and_times_give_the_same_levels():
    times = np.sort(np.random.default_rng(0).uniform(0.0, 120.0, 4000))
    a, b = Blinker(seed=9), Blinker(seed=9)
    np.testing.assert_array_equal(sample(a, times), sample(b, times))
    assert not np.array_equal(sample(Blinker(seed=10), times), sample(Blinker(seed=9), times))


def test_the_schedule_does_not_depend_on_how_often_it_is_read():
    fine = np.arange(0.0, 60.0, 0.001)
    coarse = fine[::37]
    np.testing.assert_array_equal(sample(Blinker(seed=4), fine)[::37], sample(Blinker(seed=4), coarse))


def test_switched_off_it_finishes_the_blink_then_stays_open():
    b = Blinker(seed=3)
    times = np.arange(0.0, 30.0, 0.005)
    levels = sample(b, times)
    t_mid = times[np.argmax(levels > 0.5)]                    # in the middle of a blink
    b2 = Blinker(seed=3)
    sample(b2, times[times <= t_mid])
    b2.set_auto(False, t_mid)
    after = sample(b2, np.arange(t_mid, t_mid + 120.0, 0.005))
    assert after[0] > 0.5                                     # the blink under way goes on
    zero_from = np.argmax(after == 0.0)
    assert zero_from * 0.005 < 0.4 and not after[zero_from:].any()
    b2.set_auto(True, t_mid + 120.0)
    again = sample(b2, np.arange(t_mid + 120.0, t_mid + 160.0, 0.005))
    assert again.max() == 1.0


def test_trigger_blinks_at_once_and_not_twice_while_closing():
    b = Blinker(seed=1, auto=False)
    assert b.level(5.0) == 0.0
    assert b.trigger(5.0)
    assert 0.0 < b.level(5.05) < 1.0
    assert not b.trigger(5.06)                               # already closing
    levels = sample(b, np.arange(5.0, 6.0, 0.001))
    assert levels.max() == 1.0 and levels[-1] == 0.0 and b.count == 1


def test_a_trigger_while_opening_closes_again_from_where_the_lid_is():
    b = Blinker(seed=2, auto=False)
    b.trigger(0.0)
    t = np.arange(0.0, 1.0, 0.001)
    levels = sample(b, t)
    opening = np.flatnonzero((levels < 0.9) & (levels > 0.3) & (t > 0.1))[0]
    b2 = Blinker(seed=2, auto=False)
    b2.trigger(0.0)
    before = sample(b2, t[:opening + 1])
    assert b2.trigger(t[opening])
    after = sample(b2, t[opening:opening + 400])
    joined = np.concatenate([before, after])
    assert np.abs(np.diff(joined)).max() < 0.05              # no jump
    assert after.max() == 1.0 and b2.count == 2


def test_drive_combines_with_the_performers_blink_by_max():
    state = FaceState()
    state.set("blink", 0.4)
    b = Blinker(seed=1, auto=False)
    assert b.drive(state, 0.0).get("blink") == 0.4
    b.trigger(1.0)
    driven = b.drive(state, 1.12)
    assert driven.get("blink") > 0.4 and state.get("blink") == 0.4


def test_a_bad_timing_file_is_one_user_error(tmp_path):
    path = tmp_path / "blink.toml"
    path.write_text('rate = 17.0\nmin_interval = 0.8\ninterval_shape = 2.0\nclose = [0.2, 0.1]\n'
                    'hold = [0.0, 0.03]\nopen = [0.15, 0.25]\n')
    with pytest.raises(UserError, match=r"blink.toml:4:1: close: .*low <= high"):
        load_timing(path)
    path.write_text('rate = 17.0\nmin_interval = 0.1\ninterval_shape = 2.0\nclose = [0.1, 0.15]\n'
                    'hold = [0.0, 0.03]\nopen = [0.15, 0.25]\n')
    with pytest.raises(UserError, match="longest blink"):
        load_timing(path)


def press(t):
    return ControlEvent(device="pad", control="cross", raw=1.0, value=1.0, timestamp=t, kind="button")


def test_the_blink_app_action_triggers_and_switches():
    b = Blinker(seed=6)
    b.action(None, press(1.0))
    assert b.level(1.05) > 0.0 and b.count == 1
    b.action("off", press(2.0))
    assert not b.auto and not sample(b, np.arange(2.5, 60.0, 0.01)).any()
    b.action("toggle", press(60.0))
    assert b.auto and sample(b, np.arange(60.0, 90.0, 0.01)).max() == 1.0
    with pytest.raises(UserError, match="unknown blink action 'twice'"):
        b.action("twice", press(91.0))


def test_a_mapping_button_bound_to_the_blink_action_blinks(tmp_path):
    from puppeteer.mapping.engine import MappingEngine
    from puppeteer.mapping.loader import load_mapping
    path = tmp_path / "m.toml"
    path.write_text('[[map]]\ncontrol = "cross"\naction = "blink"\n')
    state = FaceState()
    engine = MappingEngine(state, load_mapping(path))
    b = Blinker(seed=2, auto=False)
    engine.on_action("blink", b.action)
    engine.step([press(3.0)], 3.0)
    assert b.count == 1 and b.level(3.1) > 0.5
