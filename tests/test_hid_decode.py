"""Decoding input reports: a real DualSense report, signed fields, arrays, junk."""

from pathlib import Path

from hypothesis import given, settings, strategies as st

from puppeteer.inputs.hid.decode import HAT_NEUTRAL, ReportDecoder, pad_controls
from puppeteer.inputs.hid.descriptor import parse
from puppeteer.inputs.hid.replay import parse_recording

DATA = Path(__file__).parent / "data" / "hid"


def recording(name):
    return parse_recording((DATA / f"{name}.txt").read_text())[0]


def decoder_for(data: bytes) -> ReportDecoder:
    d = parse(data)
    return ReportDecoder(d, pad_controls(d))


def test_real_dualsense_neutral_report_reads_the_documented_bytes():
    rec = recording("dualsense")
    report = rec.events[0][1]   # the sample neutral USB report published with the descriptor
    values = decoder_for(rec.descriptor).decode(report)
    assert [values[a] for a in ("x", "y", "z", "rz", "rx", "ry")] == list(report[1:7])
    assert values["hat"] == HAT_NEUTRAL                 # 0x8 in the low nibble of byte 8
    assert not any(values[f"button_{i}"] for i in range(1, 16))


def test_each_dualshock4_button_bit_maps_to_its_own_button():
    rec = recording("dualshock4")
    dec = decoder_for(rec.descriptor)
    for n in range(1, 15):
        report = bytearray(64)
        report[0] = 1
        bit = 36 + n - 1  # buttons follow the 4-bit hat after the four stick bytes
        report[1 + bit // 8] |= 1 << (bit % 8)
        values = dec.decode(bytes(report))
        assert [k for k in values if k.startswith("button_") and values[k]] == [f"button_{n}"]
        assert values["hat"] == 0


def test_signed_sixteen_bit_axes():
    dec = decoder_for(bytes.fromhex("05 01 09 30 09 31 16 00 80 26 ff 7f 75 10 95 02 81 02"))
    assert dec.decode((-12345).to_bytes(2, "little", signed=True) + (32767).to_bytes(2, "little")) \
        == {"x": -12345, "y": 32767}


def test_button_array_slots_press_the_buttons_they_name():
    # two 8-bit slots that each name one of buttons 1..16 (0 = none), as keyboards and some pads do
    dec = decoder_for(bytes.fromhex("05 09 19 01 29 10 15 01 25 10 75 08 95 02 81 00"))
    values = dec.decode(bytes([3, 16]))
    assert {k for k, v in values.items() if v} == {"button_3", "button_16"}
    assert len(values) == 16
    assert not any(dec.decode(bytes([0, 0])).values())


def test_short_and_unknown_reports_are_counted_not_decoded():
    dec = decoder_for(recording("dualshock4").descriptor)
    assert dec.decode(bytes([1, 0x80, 0x80])) == {}
    assert dec.decode(bytes([0x42] + [0] * 63)) == {}
    assert dec.decode(b"") == {}
    assert dec.bad == {"short_report": 1, "unknown_report_id": 1, "empty_report": 1}


def test_a_known_report_without_pad_controls_is_not_an_error():
    dec = decoder_for(recording("saitek").descriptor)
    assert dec.decode(bytes([2, 3])) == {} and not dec.bad


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(["dualshock4", "dualsense", "sixaxis", "saitek"]), st.binary(max_size=80))
def test_fuzz_reports_never_raise_and_stay_in_field_range(name, report):
    rec = recording(name)
    dec = decoder_for(rec.descriptor)
    values = dec.decode(report)
    controls = {c.name: c for c in dec.controls}
    for key, value in values.items():
        c = controls[key]
        if c.kind == "hat":
            assert value == HAT_NEUTRAL or c.low <= value <= c.high
        elif c.kind == "button":
            assert value in (0, 1)
        elif c.field.signed:
            assert -(1 << (c.field.bit_size - 1)) <= value < 1 << (c.field.bit_size - 1)
        else:
            assert 0 <= value < 1 << c.field.bit_size
