"""Message decoding: 14-bit CC pairs, NRPN/RPN, pitch bend, notes, aftertouch, ignored system messages."""

import mido
import pytest

from puppeteer.inputs.midi.decode import MidiDecoder


def cc(ch, n, v):
    return mido.Message("control_change", channel=ch, control=n, value=v)


def feed(dec, *messages, t=0.0):
    out = []
    for m in messages:
        out += dec.decode(m, t)
    return out


def by_control(events):
    return {e.control: e for e in events}


def test_seven_bit_cc_uses_one_based_channels():
    (ev,) = feed(MidiDecoder("d"), cc(0, 7, 100))
    assert ev.control == "cc:1:7" and ev.raw == 100 and ev.value == pytest.approx(100 / 127)


def test_fourteen_bit_pair_combines_msb_and_lsb():
    dec = MidiDecoder("d")
    msb, lsb = 0x45, 0x21
    out = by_control(feed(dec, cc(2, 1, msb), cc(2, 33, lsb)))
    assert out["cc:3:1"].raw == msb and out["cc:3:33"].raw == lsb   # the 7-bit events still come
    assert out["cc14:3:1"].raw == (msb << 7) | lsb
    assert out["cc14:3:1"].value == pytest.approx(((msb << 7) | lsb) / 16383)


def test_lone_lsb_refines_a_paired_control():
    dec = MidiDecoder("d")
    feed(dec, cc(0, 4, 10), cc(0, 36, 0))
    out = by_control(feed(dec, cc(0, 36, 99)))
    assert out["cc14:1:4"].raw == (10 << 7) | 99


def test_msb_without_lsb_is_flushed_after_the_window_with_lsb_zero():
    dec = MidiDecoder("d")
    feed(dec, cc(0, 4, 10), cc(0, 36, 5), t=0.0)            # pair learned
    assert not [e for e in feed(dec, cc(0, 4, 20), t=1.0) if e.control.startswith("cc14")]
    assert dec.next_deadline() == pytest.approx(1.0 + dec.pair_window)
    assert dec.flush(1.0 + dec.pair_window / 2) == []
    (late,) = dec.flush(1.0 + dec.pair_window)
    assert late.control == "cc14:1:4" and late.raw == 20 << 7 and late.timestamp == 1.0


def test_a_seven_bit_controller_never_emits_fourteen_bit_events():
    dec = MidiDecoder("d")
    events = feed(dec, cc(0, 0, 64), cc(0, 1, 3), t=0.0) + dec.flush(10.0, force=True)
    assert all(not e.control.startswith("cc14") for e in events)


def test_nrpn_fourteen_bit_value():
    dec = MidiDecoder("d")
    param, value = (3 << 7) | 17, 9000
    out = feed(dec, cc(0, 99, 3), cc(0, 98, 17), cc(0, 6, value >> 7), cc(0, 38, value & 127))
    assert [e.control for e in out] == [f"nrpn:1:{param}"]   # selection and data CCs are consumed
    assert out[0].raw == value and out[0].value == pytest.approx(value / 16383)


def test_seven_bit_nrpn_reaches_full_scale():
    dec = MidiDecoder("d")
    feed(dec, cc(0, 99, 0), cc(0, 98, 5), cc(0, 6, 127))
    (ev,) = dec.flush(1.0)
    assert ev.control == "nrpn:1:5" and ev.value == 1.0


def test_rpn_increment_decrement_and_null():
    dec = MidiDecoder("d")
    up, down = feed(dec, cc(1, 101, 0), cc(1, 100, 2), cc(1, 96, 0), cc(1, 97, 0))
    assert (up.control, up.value, up.relative) == ("rpn:2:2", 1.0, True)
    assert down.value == -1.0
    feed(dec, cc(1, 101, 127), cc(1, 100, 127))               # RPN null
    (plain,) = feed(dec, cc(1, 6, 50))
    assert plain.control == "cc:2:6"                           # data entry is a plain CC again


def test_pitch_bend_notes_aftertouch_program():
    dec = MidiDecoder("d")
    out = feed(dec, mido.Message("pitchwheel", channel=0, pitch=8191),
               mido.Message("note_on", channel=9, note=36, velocity=64),
               mido.Message("note_on", channel=9, note=36, velocity=0),
               mido.Message("aftertouch", channel=0, value=30),
               mido.Message("polytouch", channel=0, note=60, value=31),
               mido.Message("program_change", channel=0, program=12))
    bend, on, off, at, poly, prog = out
    assert bend.control == "pitchbend:1" and bend.value == 1.0
    assert (on.control, on.velocity) == ("note:10:36", pytest.approx(64 / 127))
    assert off.value == 0.0 and off.velocity == 0.0
    assert at.control == "aftertouch:1" and poly.control == "polytouch:1:60"
    assert prog.control == "program:1" and prog.raw == 12


@pytest.mark.parametrize("msg", [mido.Message("clock"), mido.Message("active_sensing"),
                                 mido.Message("sysex", data=[1, 2, 3]), mido.Message("start"),
                                 mido.Message("songpos", pos=3)])
def test_system_messages_are_ignored_and_counted(msg):
    dec = MidiDecoder("d")
    assert feed(dec, msg) == []
    assert dec.ignored[msg.type] == 1
