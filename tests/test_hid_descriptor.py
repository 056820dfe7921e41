"""The report-descriptor parser on four real descriptors, on malformed input, and under fuzzing."""

from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from puppeteer.inputs.hid.decode import pad_controls
from puppeteer.inputs.hid.descriptor import DescriptorError, items, parse
from puppeteer.inputs.hid.replay import parse_recording

DATA = Path(__file__).parent / "data" / "hid"


def descriptor(name: str) -> bytes:
    return parse_recording((DATA / f"{name}.txt").read_text())[0].descriptor


def layout(name: str) -> dict[str, tuple[int, int, int, int]]:
    """name -> (report id, byte offset in the report including the ID byte, bits, logical max)."""
    out = {}
    for c in pad_controls(parse(descriptor(name))):
        f = c.field
        out[c.name] = (f.report_id, 1 + f.bit_offset // 8, f.bit_size, f.logical_max)
    return out


def test_dualshock4_axes_hat_buttons_at_documented_offsets():
    # DS4 USB input report 1: sticks in bytes 1-4, hat in the low nibble of byte 5, buttons from
    # its high nibble, L2/R2 analog in bytes 8 and 9, 64 bytes in all.
    d = parse(descriptor("dualshock4"))
    got = layout("dualshock4")
    assert [got[a][1] for a in ("x", "y", "z", "rz", "hat", "rx", "ry")] == [1, 2, 3, 4, 5, 8, 9]
    assert got["hat"][2:] == (4, 7)
    assert all(got[a][2:] == (8, 255) for a in ("x", "y", "z", "rz", "rx", "ry"))
    buttons = [n for n in got if n.startswith("button_")]
    assert buttons == [f"button_{i}" for i in range(1, 15)]
    assert d.report_bytes[1] + 1 == 64
    assert d.uses_report_ids and d.is_game_controller


def test_dualsense_matches_its_published_report_map():
    # nondebug/dualsense: X Y Z Rz Rx Ry in bytes 1-6, hat in byte 8, 15 buttons (square .. mute).
    got = layout("dualsense")
    assert [got[a][1] for a in ("x", "y", "z", "rz", "rx", "ry", "hat")] == [1, 2, 3, 4, 5, 6, 8]
    assert len([n for n in got if n.startswith("button_")]) == 15
    assert got["button_1"][1] == 8 and got["button_5"][1] == 9 and got["button_13"][1] == 10


def test_sixaxis_buttons_and_sticks():
    # DS3 report 1: a constant byte, 19 buttons from byte 2, sticks X Y Z Rz in bytes 6-9.
    got = layout("sixaxis")
    assert [got[a][1] for a in ("x", "y", "z", "rz")] == [6, 7, 8, 9]
    assert len([n for n in got if n.startswith("button_")]) == 19
    assert got["button_1"][1] == 2 and "hat" not in got
    assert parse(descriptor("sixaxis")).is_game_controller  # Joystick application


def test_saitek_rudder_throttle_on_the_simulation_page_and_zero_size_padding():
    got = layout("saitek")
    assert [got[a][1] for a in ("x", "y", "rudder", "throttle")] == [1, 2, 3, 4]
    assert len([n for n in got if n.startswith("button_")]) == 12
    hat = [c for c in pad_controls(parse(descriptor("saitek"))) if c.name == "hat"][0]
    assert (hat.field.bit_offset, hat.field.bit_size) == (32 + 12, 4)
    # the force-feedback reports are output/feature only; report 2 is a short vendor input
    d = parse(descriptor("saitek"))
    assert set(d.report_bytes) == {1, 2}


def test_signed_minimum_and_four_byte_items():
    # Logical Minimum -127 (15 81), Logical Maximum 127, 16-bit field; a 4-byte Logical Maximum
    data = bytes.fromhex("05 01 09 05 a1 01 09 30 15 81 25 7f 75 10 95 01 81 02"
                         " 09 31 15 00 27 ff ff 00 00 75 10 95 01 81 02 c0")
    x, y = parse(data).fields
    assert (x.logical_min, x.logical_max, x.signed) == (-127, 127, True)
    assert (y.logical_min, y.logical_max, y.signed) == (0, 65535, False)
    assert (y.bit_offset, parse(data).report_bytes[0]) == (16, 4)


def test_one_byte_ff_maximum_reads_unsigned_unless_minimum_is_negative():
    unsigned = parse(bytes.fromhex("09 30 15 00 25 ff 75 08 95 01 81 02")).fields[0]
    signed = parse(bytes.fromhex("09 30 15 80 25 ff 75 08 95 01 81 02")).fields[0]
    assert unsigned.logical_max == 255 and signed.logical_max == -1


def test_push_pop_restores_globals():
    data = bytes.fromhex("05 01 75 08 95 01 15 00 26 ff 00 a4 75 10 b4 09 30 81 02")
    (f,) = parse(data).fields
    assert f.bit_size == 8


@pytest.mark.parametrize("hexdata, problem", [
    ("05", "truncated"),
    ("c0", "End Collection"),
    ("a1 01", "without End"),
    ("b4", "Pop"),
    ("85 00", "report ID"),
    ("75 21", "over 32"),
    ("19 10 29 01 75 01 95 01 81 02", "usage range"),
    ("fe 05 01", "long item"),
])
def test_malformed_descriptors_raise_descriptor_error(hexdata, problem):
    with pytest.raises(DescriptorError, match=problem):
        parse(bytes.fromhex(hexdata))


def test_long_items_are_skipped():
    data = bytes.fromhex("fe 02 10 aa bb 09 30 75 08 95 01 81 02")
    assert [t for t, *_ in items(data)] == [2, 1, 1, 0]
    assert len(parse(data).fields) == 1


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=200))
def test_fuzz_random_bytes_raise_only_descriptor_error(data):
    try:
        d = parse(data)
    except DescriptorError:
        return
    for f in d.fields:
        assert 0 < f.bit_size <= 32
        assert f.bit_offset + f.bit_size <= d.report_bytes[f.report_id] * 8


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(["dualshock4", "dualsense", "sixaxis", "saitek"]),
       st.lists(st.tuples(st.integers(0, 1000), st.integers(0, 255)), max_size=6),
       st.integers(0, 700))
def test_fuzz_mutated_real_descriptors(name, edits, cut):
    data = bytearray(descriptor(name))
    for pos, value in edits:
        data[pos % len(data)] = value
    try:
        parse(bytes(data[:cut]))
    except DescriptorError:
        pass
