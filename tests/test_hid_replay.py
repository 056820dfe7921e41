"""The hid-recorder replay backend: file format, hidapi-shaped interface, pacing, unplugging."""

from pathlib import Path

import pytest

from puppeteer.errors import UserError
from puppeteer.inputs.hid.replay import ReplayBackend, parse_recording

DATA = Path(__file__).parent / "data" / "hid"


def test_parse_reads_descriptor_ids_and_events():
    rec = parse_recording((DATA / "dualshock4.txt").read_text())[0]
    assert (rec.vendor_id, rec.product_id, rec.bus) == (0x054C, 0x09CC, 3)
    assert len(rec.descriptor) == 507 and rec.events and all(len(e) == 64 for _, e in rec.events)
    assert [t for t, _ in rec.events] == sorted(t for t, _ in rec.events)


def test_multi_device_recordings_keep_devices_apart():
    text = "D: 0\nR: 2 09 30\nI: 3 0001 0002\nD: 1\nR: 2 09 31\nI: 3 0003 0004\nD: 0\nE: 0.1 1 05\n"
    a, b = parse_recording(text)
    assert (a.product_id, b.product_id) == (2, 4) and a.events and not b.events


@pytest.mark.parametrize("text, problem", [
    ("R: 3 05 01\n", "length 3 but 2"),
    ("R: 1 05\nE: soon 1 00\n", "bad timestamp"),
    ("R: 1 05\nX: hello\n", "unknown line type 'X'"),
    ("N: no descriptor\n", "no 'R:'"),
    ("R: 1 zz\n", "hex"),
])
def test_bad_recordings_give_one_line_with_the_line_number(text, problem):
    with pytest.raises(UserError, match=problem) as info:
        parse_recording(text, "take.txt")
    assert "\n" not in str(info.value) and "take.txt" in str(info.value)


def test_backend_looks_like_hidapi():
    backend = ReplayBackend(DATA / "sixaxis.txt", speed=0)
    (info,) = backend.enumerate()
    assert (info["vendor_id"], info["product_id"], info["usage_page"], info["usage"]) == (0x054C, 0x0268, 1, 4)
    dev = backend.open_path(info["path"])
    assert bytes(dev.get_report_descriptor(4096))[:2] == b"\x05\x01"
    dev.set_nonblocking(1)
    reports = []
    while chunk := dev.read(64):
        reports.append(chunk)
    assert len(reports) == 3 and all(isinstance(r, list) and len(r) == 49 for r in reports)
    assert dev.read(64, 5) == []  # finished, not looping: silent, not an error
    dev.close()
    with pytest.raises(ValueError):
        dev.read(64)


def test_real_time_pacing_holds_back_future_reports():
    backend = ReplayBackend(DATA / "sixaxis.txt", speed=0.001)  # 1000 x slower: 10 ms -> 10 s
    dev = backend.open_path(backend.paths()[0])
    assert dev.read(64) != []      # the first report is due at once
    assert dev.read(64) == []      # the next is seconds away; a non-blocking read returns nothing


def test_unplug_fails_reads_and_opens_until_replugged():
    backend = ReplayBackend(DATA / "saitek.txt", speed=0, loop=True)
    path = backend.paths()[0]
    dev = backend.open_path(path)
    assert dev.read(64)
    backend.unplug(path)
    with pytest.raises(OSError):
        dev.read(64)
    with pytest.raises(OSError):
        backend.open_path(path)
    assert backend.enumerate() == []
    backend.replug(path)
    assert backend.open_path(path).read(64)


def test_missing_file_is_a_user_error():
    with pytest.raises(UserError, match="cannot read HID recording"):
        ReplayBackend(DATA / "nope.txt")
