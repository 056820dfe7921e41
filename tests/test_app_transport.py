"""Transport for playback: play, pause, seek, loop and speed, stepped by the loop's clock."""

import pytest

from puppeteer.app.transport import Transport


def test_plays_at_speed_and_stops_at_the_end():
    t = Transport(2.0)
    t.set_speed(2.0)
    assert t.advance(0.25) == pytest.approx(0.5)
    t.advance(5.0)
    assert t.position == 2.0 and not t.playing and t.finished
    t.play()
    assert t.position == 0.0 and t.playing


def test_loop_wraps_and_pause_holds():
    t = Transport(1.0, loop=True)
    t.advance(1.25)
    assert t.position == pytest.approx(0.25) and t.playing
    t.toggle()
    t.advance(0.5)
    assert t.position == pytest.approx(0.25)


def test_seek_is_clamped():
    t = Transport(3.0)
    t.seek(-1)
    assert t.position == 0.0
    t.seek(5, relative=True)
    assert t.position == 3.0
    with pytest.raises(ValueError):
        t.set_speed(0)
    with pytest.raises(ValueError):
        Transport(-1)
