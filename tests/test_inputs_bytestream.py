"""The raw-byte front end: running status, real-time interleaving, junk counting, SysEx caps."""

import mido
from hypothesis import given, settings, strategies as st

from puppeteer.inputs.midi.bytestream import ByteStream


def msgs(data, stream=None):
    return (stream or ByteStream()).feed(bytes(data))


def test_running_status_expands_to_full_messages():
    out = msgs([0xB0, 7, 10, 8, 20, 9, 30])
    assert [(m.type, m.control, m.value) for m in out] == [("control_change", 7, 10),
                                                          ("control_change", 8, 20),
                                                          ("control_change", 9, 30)]


def test_running_status_for_two_byte_messages():
    out = msgs([0xC2, 5, 6])
    assert [(m.type, m.channel, m.program) for m in out] == [("program_change", 2, 5), ("program_change", 2, 6)]


def test_realtime_inside_a_message_does_not_break_it():
    out = msgs([0x90, 60, 0xF8, 100, 0xFE])
    kinds = [m.type for m in out]
    assert kinds == ["clock", "note_on", "active_sensing"]
    assert out[1].note == 60 and out[1].velocity == 100


def test_system_common_cancels_running_status():
    stream = ByteStream()
    out = msgs([0xB0, 1, 2, 0xF6, 3, 4], stream)
    assert [m.type for m in out] == ["control_change", "tune_request"]
    assert stream.bad["stray_data"] == 2


def test_junk_is_counted_and_skipped():
    stream = ByteStream()
    out = msgs([5, 0xF4, 0xB0, 1, 0x90, 60, 100, 0xF7, 0xFD], stream)
    assert [(m.type, m.note) for m in out] == [("note_on", 60)]
    assert stream.bad == {"stray_data": 1, "undefined_status": 2, "truncated": 1, "stray_eox": 1}


def test_sysex_passes_whole_and_overflow_is_dropped():
    small = ByteStream(max_sysex=16)
    out = msgs([0xF0, 1, 2, 3, 0xF7], small)
    assert out[0].type == "sysex" and list(out[0].data) == [1, 2, 3]
    flood = msgs([0xF0] + [7] * 1000 + [0xF7, 0xB0, 7, 99], small)
    assert [(m.type, m.value) for m in flood] == [("control_change", 99)]
    assert small.bad["sysex_overflow"] == 1


def test_sysex_cut_by_a_status_is_counted():
    stream = ByteStream()
    out = msgs([0xF0, 1, 2, 0x90, 60, 1], stream)
    assert [m.type for m in out] == ["note_on"]
    assert stream.bad["truncated_sysex"] == 1


def test_values_outside_byte_range_are_counted_not_raised():
    stream = ByteStream()
    assert stream.feed([300, -1, 0xB0, 1, 2]) [0].value == 2
    assert stream.bad["not_a_byte"] == 2


good = st.lists(st.sampled_from([
    mido.Message("control_change", channel=3, control=7, value=100),
    mido.Message("note_on", channel=0, note=64, velocity=90),
    mido.Message("pitchwheel", channel=1, pitch=-1234),
    mido.Message("program_change", channel=9, program=5),
    mido.Message("clock"),
]), min_size=1, max_size=20)


@settings(max_examples=60, deadline=None)
@given(good, st.lists(st.integers(0, 64), max_size=8))
def test_chunking_never_changes_the_result(messages, cuts):
    data = b"".join(bytes(m.bytes()) for m in messages)
    whole = ByteStream().feed(data)
    stream, pieces, last = ByteStream(), [], 0
    for cut in sorted(c % (len(data) + 1) for c in cuts) + [len(data)]:
        pieces.extend(stream.feed(data[last:cut]))
        last = cut
    assert pieces == whole == messages
