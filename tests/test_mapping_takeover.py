"""Soft takeover: jump, pickup and scaled."""

import pytest

from puppeteer.mapping.takeover import Takeover


def test_jump_follows_at_once():
    t = Takeover("jump")
    assert t(0.9, 0.1) == 0.9


def test_pickup_waits_until_the_control_reaches_the_value():
    t = Takeover("pickup", band=0.02)
    current = 0.5
    assert t(0.1, current) is None
    assert t(0.3, current) is None
    assert t(0.49, current) == 0.49            # within the band: picked up
    assert t(0.2, current) == 0.2              # and follows from then on


def test_pickup_engages_when_the_control_jumps_across():
    t = Takeover("pickup", band=0.01)
    assert t(0.2, 0.5) is None
    assert t(0.8, 0.5) == 0.8


def test_pickup_resets_after_an_outside_change():
    t = Takeover("pickup")
    t(0.5, 0.5)
    t.reset()
    assert t(0.6, 0.1) is None


def test_scaled_moves_towards_the_ends_without_jumping():
    t = Takeover("scaled", band=0.0)
    current = 0.2
    assert t(0.6, current) is None                # first event only records the position
    up = t(0.8, current)                          # 0.2 of the 0.4 travel left -> half the rest
    assert up == pytest.approx(current + (0.8 - 0.6) * (1 - current) / (1 - 0.6))
    assert t(1.0, up) == pytest.approx(1.0)       # meets the control at the end
    t2 = Takeover("scaled", band=0.0)
    t2(0.6, 0.9)
    down = t2(0.3, 0.9)
    assert down == pytest.approx(0.9 - 0.3 * 0.9 / 0.6)
    assert t2(0.0, down) == pytest.approx(0.0)


def test_scaled_becomes_direct_once_value_and_position_agree():
    t = Takeover("scaled", band=0.02)
    t(0.5, 0.3)
    v = t(1.0, 0.3)
    assert v == pytest.approx(1.0)
    assert t.engaged is False
    assert t(0.99, 0.99) == 0.99 and t.engaged
    assert t(0.4, 0.99) == 0.4


def test_unknown_mode_is_refused():
    with pytest.raises(ValueError, match="jump, pickup, scaled"):
        Takeover("snap")
