"""The serial packetizers: good frames, every kind of garbage, and fuzzing."""

import math

import pytest
from hypothesis import given, settings, strategies as st

from puppeteer.inputs.serial.firmata import FirmataPacketizer
from puppeteer.inputs.serial.framed import FramedPacketizer, crc8, encode
from puppeteer.inputs.serial.lines import DeejLines, NumberLines
from puppeteer.inputs.serial.simulator import frame_bytes


def primed(p):
    """Past the first line, which is always dropped as possibly partial."""
    p.feed(b"\n")
    return p


def test_deej_lines_normalise_and_learn_the_width_after_three_frames_agree():
    p = primed(DeejLines())
    assert p.feed(b"0|512|1023\r\n" * 2) == [] and p.channels is None
    assert p.feed(b"0|512|1023\r\n") == [[0.0, 512 / 1023, 1.0]]
    assert p.channels == 3 and p.bad["partial_line"] == 1 and p.bad["unsettled_width"] == 2


@pytest.mark.parametrize("line, reason", [
    (b"1|2\n", "field_count"),
    (b"1|2|x\n", "not_a_number"),
    (b"1|2|1024\n", "out_of_range"),
    (b"1|-1|3\n", "out_of_range"),
    (b"nan|inf|1\n", "not_a_number"),
    (b"\xff\xfe|1|2\n", "not_text"),
])
def test_deej_bad_lines_are_counted_and_dropped(line, reason):
    p = primed(DeejLines(channels=3))
    assert p.feed(line) == []
    assert p.bad[reason] == 1
    assert p.feed(b"1|2|3\n") == [[1 / 1023, 2 / 1023, 3 / 1023]]


def test_partial_first_line_and_split_reads():
    p = DeejLines(channels=2)
    assert p.feed(b"23|1000\n10|") == []           # opened mid-line: "23" may be a cut "1023"
    assert p.feed(b"20") == [] and p.feed(b"\n") == [[10 / 1023, 20 / 1023]]


def test_overlong_lines_are_discarded_up_to_the_next_newline():
    p = primed(DeejLines(channels=2))
    assert p.feed(b"7" * 300) == [] and p.feed(b"7" * 300) == []
    assert p.feed(b"|1\n1|2\n") == [[1 / 1023, 2 / 1023]]
    assert p.bad["overlong_line"] >= 1


def test_number_lines_with_a_range_commas_or_spaces():
    p = primed(NumberLines(-1.0, 1.0, channels=3))
    assert p.feed(b"-1, 0 ,1\n0.5 0.5 -0.5\n") == [[0.0, 0.5, 1.0], [0.75, 0.75, 0.25]]
    for junk, reason in ((b"nan 0 0\n", "not_finite"), (b"inf 0 0\n", "not_finite"),
                         (b"2 0 0\n", "out_of_range"), (b"a b c\n", "not_a_number")):
        before = p.bad[reason]
        assert p.feed(junk) == [] and p.bad[reason] == before + 1
    with pytest.raises(ValueError):
        NumberLines(1.0, 1.0)


def test_crc8_matches_the_smbus_check_value():
    assert crc8(b"123456789") == 0xF4  # the catalogue check value of CRC-8/SMBUS


def test_framed_frames_survive_garbage_false_syncs_and_split_reads():
    p = FramedPacketizer(channels=3)
    good = encode([0, 512, 1023])
    stream = b"\x00\xa5\xff" + good[:5] + b"\xa5\x03\x01" + good + good[:4]
    frames = p.feed(stream)
    assert frames == [[0.0, 512 / 1023, 1.0]]
    assert p.feed(good[4:]) == [[0.0, 512 / 1023, 1.0]]
    assert p.bad["garbage_bytes"] > 0 and p.bad["bad_length"] >= 1


def test_framed_rejects_bad_checksum_wrong_width_and_out_of_range():
    p = FramedPacketizer(channels=2)
    corrupt = bytearray(encode([1, 2]))
    corrupt[2] ^= 0x40
    assert p.feed(bytes(corrupt)) == [] and p.bad["bad_checksum"] == 1
    assert p.feed(encode([1, 2, 3])) == [] and p.bad["field_count"] == 1
    assert p.feed(encode([1, 2000])) == [] and p.bad["out_of_range"] == 1
    assert p.feed(encode([1023, 0])) == [[1.0, 0.0]]
    with pytest.raises(ValueError):
        encode([])


def test_firmata_analog_messages_and_skipped_traffic():
    p = FirmataPacketizer(pins=4)
    assert p.greeting() == bytes([0xC0, 1, 0xC1, 1, 0xC2, 1, 0xC3, 1])
    stream = (bytes([0x42])                                # stray data before any status
              + bytes([0xF9, 2, 5])                        # version report
              + bytes([0xF0, 0x79, 1, 2, 3, 0xF7])         # SysEx firmware name
              + bytes([0xE1, 1023 & 0x7F, 1023 >> 7])      # A1 = 1023
              + bytes([0x90, 3, 0])                         # digital port
              + bytes([0xE2, 0, 4])                         # A2 = 512
              + bytes([0xE9, 1, 1])                         # a pin we did not ask for
              + bytes([0xE0, 5]))                           # truncated ...
    assert p.feed(stream) == [{1: 1.0}, {2: 512 / 1023}]
    assert p.feed(bytes([0xE0, 0, 0])) == [{0: 0.0}]
    assert p.bad["stray_data"] == 1 and p.bad["truncated_message"] == 1


@pytest.mark.parametrize("protocol", ["deej", "numbers", "framed"])
def test_simulator_frames_decode_back(protocol):
    p = {"deej": DeejLines(8), "numbers": NumberLines(0, 1023, 8), "framed": FramedPacketizer(8)}[protocol]
    values = [i / 7 for i in range(8)]
    data = frame_bytes(protocol, values)
    frames = p.feed(b"\n" + data + data) if protocol != "framed" else p.feed(data)
    assert frames and all(math.isclose(a, b, abs_tol=0.5 / 1023) for a, b in zip(frames[-1], values))


def assert_frames_valid(frames, channels):
    for f in frames:
        items = f.values() if isinstance(f, dict) else f
        assert all(0.0 <= v <= 1.0 and math.isfinite(v) for v in items)
        if not isinstance(f, dict):
            assert len(f) == channels


@settings(max_examples=200, deadline=None)
@given(st.lists(st.binary(max_size=64), max_size=12))
def test_fuzz_every_reader_never_raises_and_only_gives_sane_frames(chunks):
    for p in (DeejLines(4), NumberLines(-5, 5, 4), FramedPacketizer(4), FirmataPacketizer(4)):
        for chunk in chunks:
            assert_frames_valid(p.feed(chunk), 4)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.lists(st.integers(0, 1023), min_size=4, max_size=4), min_size=1, max_size=5),
       st.binary(max_size=40), st.integers(1, 7))
def test_fuzz_good_frames_between_garbage_are_recovered(frames, junk, split):
    p = FramedPacketizer(4)
    stream = b"".join(junk + encode(f) for f in frames)
    got = []
    for i in range(0, len(stream), split):
        got.extend(p.feed(stream[i:i + split]))
    expected = [[v / 1023 for v in f] for f in frames]
    # junk can fake a frame only by matching a CRC; every real frame still comes through in order
    it = iter(got)
    assert all(any(g == e for g in it) for e in expected)


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=70))
def test_table_crc_equals_the_bitwise_crc_the_sketch_computes(data):
    from puppeteer.inputs.serial.framed import _crc8_bitwise
    assert crc8(data) == _crc8_bitwise(data)



def test_every_protocol_says_how_many_bytes_wait_for_the_rest_of_their_frame():
    # what an unplug loses: the soak's serial ledger checks it against what a pty can hold
    from puppeteer.inputs.serial.firmata import ANALOG
    framed, deej, firmata = FramedPacketizer(2), DeejLines(2), FirmataPacketizer(2)
    frame = encode([512, 256])
    assert framed.feed(frame[:-3]) == [] and framed.buffered == len(frame) - 3
    assert len(framed.feed(frame[-3:])) == 1 and framed.buffered == 0
    deej.feed(b"\n512|256\n1023|")
    assert deej.buffered == len(b"1023|")
    firmata.feed(bytes([ANALOG | 1, 0x10]))
    assert firmata.buffered == 1
    assert firmata.feed(bytes([0x03])) == [{1: (0x10 | 0x03 << 7) / 1023}] and firmata.buffered == 0
    firmata.feed(bytes([ANALOG | 1, 0x10]))
    for packetizer in (framed, deej, firmata):
        packetizer.feed(b"\xa5")          # a sync byte or a stray byte, left pending or counted
        packetizer.reset()
        assert packetizer.buffered == 0
