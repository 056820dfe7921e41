"""SerialSource over a pseudo-terminal, opened by path like a real port; unplug and replug."""

import pytest

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.serial.adapter import SerialSource
from puppeteer.inputs.serial.ports import PortInfo, find_port
from puppeteer.inputs.serial.profile import SerialProfile, get, load_profiles, make_packetizer
from puppeteer.inputs.serial.simulator import SliderBoxSimulator


def collect(queue, predicate, src, timeout=2.0):
    """Events until ``predicate(latest values by channel name)`` holds; waits on the queue."""
    latest = {}
    while not predicate(latest):
        if not queue.wait(timeout):
            break
        latest.update({src.name_of(e.control): e.value for e in queue.drain()})
    return latest


@pytest.fixture
def box():
    with SliderBoxSimulator(pattern=None) as sim:
        yield sim


def open_source(queue, sim, profile=None):
    src = SerialSource(queue, sim.path, profile or get("sliderbox8"))
    src.reconnect_interval = 0.01
    return src


def test_frames_from_the_pty_become_slider_events(box):
    queue = EventQueue()
    with open_source(queue, box) as src:
        assert src.wait_status("connected")
        box.send([i / 7 for i in range(8)])
        latest = collect(queue, lambda v: len(v) == 8, src)
    assert latest == pytest.approx({f"slider{i + 1}": round(i / 7 * 1023) / 1023 for i in range(8)})
    assert src.device_path == box.path


def test_junk_on_the_line_is_counted_and_the_last_good_values_hold(box):
    queue = EventQueue()
    with open_source(queue, box) as src:
        assert src.wait_status("connected")
        box.send([0.25] * 8)
        collect(queue, lambda v: v.get("slider8") == pytest.approx(0.25, abs=1e-3), src)
        box.write(b"\xa5\x08" + bytes(range(40)) + b"hello\n\xa5\x30")
        box.send([0.75] + [0.25] * 7)
        latest = collect(queue, lambda v: "slider1" in v, src)
        assert latest == {"slider1": pytest.approx(0.75, abs=1e-3)}   # only the change is sent
        assert src.values[7] == pytest.approx(0.25, abs=1e-3)
        assert sum(src.bad.values()) > 0 and src.status == "connected"


def test_unplug_marks_lost_holds_values_and_reconnects_on_replug(box):
    queue = EventQueue()
    with open_source(queue, box) as src:
        assert src.wait_status("connected")
        box.send([0.5] * 8)
        collect(queue, lambda v: len(v) == 8, src)
        held = dict(src.values)
        box.unplug()
        assert src.wait_losses(1) and src.status == "lost"
        assert "serial port" in src.message and "\n" not in src.message
        assert not queue.wait(0.05) and src.values == held and src.alive
        box.replug()
        assert src.wait_status("connected")
        box.send([0.9] * 8)
        latest = collect(queue, lambda v: len(v) == 8, src)
        assert latest["slider3"] == pytest.approx(0.9, abs=1e-3) and src.losses == 1


def test_deej_box_on_the_same_path():
    profile = SerialProfile("deej-box", protocol="deej", baud=9600, channels=5)
    queue = EventQueue()
    with SliderBoxSimulator("deej", channels=5, pattern=None) as sim:
        with open_source(queue, sim, profile) as src:
            assert src.wait_status("connected")
            sim.write(b"12|")              # the tail of a line sent before we listened
            sim.send([0.0, 0.25, 0.5, 0.75, 1.0])
            sim.send([0.0, 0.25, 0.5, 0.75, 1.0])
            latest = collect(queue, lambda v: len(v) == 5, src)
    assert latest["channel5"] == 1.0 and latest["channel3"] == pytest.approx(512 / 1023)


def test_a_missing_port_gives_one_line_and_the_source_keeps_trying():
    src = SerialSource(EventQueue(), "/dev/ttyACM0", get("sliderbox8"))
    src.reconnect_interval = 0.01
    with src:
        assert src.wait_message() and src.status == "connecting"
        assert src.message.startswith("cannot open serial port /dev/ttyACM0:")
        assert "\n" not in src.message and src.alive


def test_discovery_by_usb_id_and_serial_number():
    ports = [PortInfo("/dev/ttyS0", None, None, None, "n/a"),
             PortInfo("/dev/ttyACM3", 0x2341, 0x0043, "A1", "Arduino Uno"),
             PortInfo("/dev/ttyACM4", 0x2341, 0x0043, "B2", "Arduino Uno")]
    ids = get("sliderbox8").ids
    assert find_port(ids, ports=ports).device == "/dev/ttyACM3"
    assert find_port(ids, "B2", ports=ports).device == "/dev/ttyACM4"
    assert find_port(((0x1234, 0x5678),), ports=ports) is None
    src = SerialSource(EventQueue(), None, SerialProfile("box", ids=((0xFFFF, 0xFFFF),)))
    src.reconnect_interval = 0.01
    with src:
        assert src.wait_message()
        assert src.message == "no serial port with USB id ffff:ffff (is the box plugged in?)"


def test_profiles_and_protocol_errors():
    box = get("sliderbox8")
    assert (box.protocol, box.baud, box.channels, box.channel_name(7)) == ("framed", 115200, 8, "slider8")
    assert [p.name for p in load_profiles()] == ["sliderbox8"]
    with pytest.raises(UserError, match="unknown serial protocol 'midi'"):
        make_packetizer("midi")
    with pytest.raises(UserError, match="unknown serial device profile"):
        get("sliderbox9")


def test_the_script_pattern_without_a_script_is_one_line():
    with pytest.raises(UserError, match="needs a script file") as err:
        SliderBoxSimulator(pattern="script")
    assert "\n" not in str(err.value)
