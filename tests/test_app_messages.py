"""On-screen messages: keyed (a condition is one line), expiring, errors and sticky ones first."""

import pytest

from puppeteer.app.messages import Messages


class Clock:
    t = 0.0

    def __call__(self):
        return self.t


def test_same_key_replaces_and_expiry_removes():
    clock = Clock()
    m = Messages(clock)
    m.say("dev lost", "error", key="dev", sticky=True)
    m.say("dev lost again", "error", key="dev", sticky=True)
    m.say("saved shot", key="shot", ttl=1.0)
    assert [x.text for x in m.lines()] == ["dev lost again", "saved shot"]
    clock.t = 2.0
    assert [x.text for x in m.lines()] == ["dev lost again"]
    assert m.clear("dev") and not m.clear("dev")
    assert m.lines() == []


def test_order_sticky_then_level_then_newest():
    clock = Clock()
    m = Messages(clock, limit=10)
    m.say("a info", key="a")
    clock.t = 0.1
    m.say("b warning", "warning", key="b")
    clock.t = 0.2
    m.say("c info", key="c")
    m.say("d sticky", "info", key="d", sticky=True)
    assert [x.text for x in m.lines()] == ["d sticky", "b warning", "c info", "a info"]


def test_limit_and_bad_level():
    m = Messages(Clock(), limit=2)
    for i in range(5):
        m.say(f"n{i}", key=str(i))
    assert len(m.lines()) == 2
    with pytest.raises(ValueError):
        m.say("x", "fatal")
