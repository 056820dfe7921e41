"""Buttons: momentary, toggle, and the triggered attack/hold/release envelope with velocity."""

import pytest

from puppeteer.mapping.envelopes import Button, Envelope


def test_envelope_phases():
    a, h, r = 0.1, 0.2, 0.4
    peak = 0.8
    env = Envelope(a, h, r)
    env.strike(peak, 10.0)
    assert env.level(10.0 + a / 2) == pytest.approx(peak / 2)
    assert env.level(10.0 + a + h / 2) == peak
    assert env.level(10.0 + a + h + r / 4) == pytest.approx(peak * 0.75)
    assert env.level(10.0 + a + h + r + 0.01) == 0.0
    assert env.active(10.0 + a) and not env.active(10.0 + a + h + r + 1e-6)


def test_restrike_starts_from_the_current_level():
    env = Envelope(0.1, 0.0, 1.0)
    env.strike(1.0, 0.0)
    mid = env.level(0.1 + 0.5)
    env.strike(1.0, 0.6)
    assert env.level(0.6) == pytest.approx(mid)   # no click back to zero


def test_momentary_toggle_trigger():
    m = Button("momentary")
    m.press(0.7, 0.0)
    assert m.update(0.0) == 0.7
    m.release(0.1)
    assert m.update(0.1) == 0.0
    t = Button("toggle")
    t.press(1.0, 0.0)
    t.release(0.1)
    assert t.update(0.2) == 1.0
    t.press(1.0, 0.3)
    assert t.update(0.3) == 0.0
    trig = Button("trigger", Envelope(0.0, 0.1, 0.0))
    trig.press(0.5, 1.0)
    trig.release(1.01)                      # releasing does not cut the envelope short
    assert trig.update(1.05) == 0.5 and trig.animating(1.05)
    assert trig.update(1.2) == 0.0
