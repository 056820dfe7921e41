"""Serial options that used to kill the reader (a zero full scale, a Firmata greeting for 300
pins) are refused with one line, and a box without ``channels`` is not fooled by one noise line."""

import pytest

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.open import open_source
from puppeteer.inputs.serial.framed import FramedPacketizer, encode
from puppeteer.inputs.serial.lines import DeejLines, NumberLines
from puppeteer.inputs.serial.profile import make_packetizer


@pytest.mark.parametrize("url, limit", [
    ("serial:/dev/null?protocol=framed&range=0,0", "empty"),          # the URL parser's own check
    ("serial:/dev/null?protocol=framed&range=0,0.5", "1..65535"),     # a full scale that rounds to 0
    ("serial:/dev/null?protocol=firmata&range=0,70000", "1..65535"),
    ("serial:/dev/null?protocol=firmata&channels=300", "1..128"),     # the URL parser's range
    ("serial:/dev/null?protocol=firmata&channels=20", "1..16"),       # the greeting's pin nibble
    ("serial:/dev/null?protocol=framed&channels=40", "1..32"),
    ("serial:/dev/null?protocol=deej&channels=0", "1..128"),
])
def test_options_that_would_kill_the_parser_are_refused_naming_the_limit(url, limit):
    with pytest.raises(UserError, match=limit):
        open_source(url, EventQueue())


def test_make_packetizer_refuses_what_a_profile_could_still_give_it():
    with pytest.raises(UserError, match="range"):
        make_packetizer("numbers", None, 0.0, 0.0)
    with pytest.raises(UserError, match="at least 1"):
        make_packetizer("deej", 0)
    with pytest.raises(UserError, match="1..65535"):
        make_packetizer("framed", 8, 0.0, 0.0)


def test_one_noise_line_does_not_fix_the_width_of_a_box_without_channels():
    p = DeejLines()
    p.feed(b"\n7\n")                         # partial first line, then one noise line "7"
    good = b"|".join(b"%d" % (100 * i) for i in range(8)) + b"\n"
    frames = p.feed(good * 4)
    assert p.channels == 8 and len(frames) == 2 and len(frames[0]) == 8
    assert p.bad["unsettled_width"] == 3     # the noise line and the first two good ones


def test_a_learned_width_is_forgotten_on_replug():
    p = FramedPacketizer()
    assert p.feed(encode([1]) * 3) == [[1 / 1023]] and p.channels == 1
    p.reset()                                # what the adapter does after reopening the port
    assert p.channels is None
    frames = p.feed(encode(list(range(8))) * 3)
    assert p.channels == 8 and frames == [[i / 1023 for i in range(8)]]


def test_number_lines_settle_the_same_way():
    p = NumberLines(0, 10)
    assert p.feed(b"\n1 2\n1 2 3\n1 2 3\n1 2 3\n") == [[0.1, 0.2, 0.3]]
