"""Hostile HID descriptors are refused with one line naming the limit, in linear time."""

import pytest

from puppeteer.inputs.hid.decode import pad_controls
from puppeteer.inputs.hid.descriptor import MAX_CONTROLS, MAX_USAGE_RANGE, DescriptorError, parse

HEAD = bytes([0x05, 0x09, 0x15, 0x00, 0x26, 0xFF, 0xFF, 0x75, 0x10, 0x95, 0x01])  # buttons, 16-bit slot


def test_an_array_of_two_usages_spanning_the_whole_page_is_refused():
    # Usage(k) Usage(0xFFFF) Input(Array), repeated: 1,048,440 controls and 635 MB before
    body = b"".join(bytes([0x09, k, 0x0A, 0xFF, 0xFF, 0x81, 0x00]) for k in range(1, 17))
    data = HEAD + body
    assert len(data) < 128 + 11
    with pytest.raises(DescriptorError, match=f"span more than {MAX_USAGE_RANGE}"):
        parse(data)


def test_many_arrays_within_the_span_still_stop_at_the_control_limit():
    body = b"".join(bytes([0x19, k, 0x2A, 0x00, 0x0F, 0x81, 0x00]) for k in range(1, 4))  # 1..3840 each
    descriptor = parse(HEAD + body)
    with pytest.raises(DescriptorError, match=f"more than {MAX_CONTROLS} controls"):
        pad_controls(descriptor)


def test_a_backwards_array_is_refused():
    with pytest.raises(DescriptorError, match="run backwards"):
        parse(HEAD + bytes([0x09, 0x20, 0x09, 0x10, 0x81, 0x00]))


def test_a_small_array_still_names_its_buttons():
    controls = pad_controls(parse(HEAD + bytes([0x19, 0x01, 0x29, 0x08, 0x81, 0x00])))
    assert [c.name for c in controls] == [f"button_{i}" for i in range(1, 9)]


def test_through_the_adapter_a_hostile_descriptor_is_one_message_not_a_stalled_reader(tmp_path):
    # 74 bytes of Usage(k) Usage(0xFFFF) Input(Array) used to stall the reader building controls
    from puppeteer.inputs.events import EventQueue
    from puppeteer.inputs.hid.adapter import HidSource
    from puppeteer.inputs.hid.replay import ReplayBackend
    data = bytes([0x05, 0x01, 0x09, 0x05, 0xA1, 0x01]) + HEAD + b"".join(
        bytes([0x09, k, 0x0A, 0xFF, 0xFF, 0x81, 0x00]) for k in range(1, 9)) + bytes([0xC0])
    recording = tmp_path / "evil.txt"
    recording.write_text(f"N: Evil Pad\nI: 3 1234 5678\nR: {len(data)} {data.hex(' ')}\nE: 0.000000 2 00 00\n")
    src = HidSource(EventQueue(), "1234:5678", backend=ReplayBackend(recording, speed=0))
    src.reconnect_interval = 0.01
    with src:
        assert src.wait_until(lambda: "span more than" in src.message, 5.0), src.message
        assert src.alive and src.status in ("connecting", "lost")
