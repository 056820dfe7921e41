"""HidSource end to end on the replay backend: events, unplug and replug, absent hardware."""

from pathlib import Path

from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.hid.adapter import HidSource, PadSelector
from puppeteer.inputs.hid.replay import ReplayBackend

import pytest

from puppeteer.errors import UserError

DATA = Path(__file__).parent / "data" / "hid"


class Named:
    """An event with its control's friendly name (events carry the device address)."""

    def __init__(self, event, src):
        self.event, self.control = event, src.model.name_of(event.control)
        self.value, self.kind, self.device, self.address = event.value, event.kind, event.device, event.control


def drain_until(queue: EventQueue, predicate, src, timeout: float = 2.0):
    """Collect events until ``predicate(events)`` holds; waits on the queue, never sleeps."""
    events = []
    while not predicate(events):
        if not queue.wait(timeout):
            break
        events.extend(Named(e, src) for e in queue.drain())
    return events


def test_replayed_dualshock4_sends_named_events():
    queue = EventQueue()
    with HidSource(queue, "054c:09cc", backend=ReplayBackend(DATA / "dualshock4.txt", speed=0)) as src:
        events = drain_until(queue, lambda ev: any(e.control == "touchpad" and e.value for e in ev), src)
        assert src.status == "connected" and src.info["product_id"] == 0x09CC
    assert {e.device for e in events} == {"dualshock4"}
    pressed = [e.control for e in events if e.kind == "button" and e.value == 1.0]
    assert [e.address for e in events if e.kind == "button" and e.value == 1.0][:2] == ["button_2", "hat_up"]
    assert pressed == ["cross", "dpad_up", "dpad_right", "dpad_down", "square", "touchpad"]
    x = [e.value for e in events if e.control == "left_stick_x"]
    assert x[0] == 0.5 and max(x) == 1.0
    assert not src.bad


def test_first_game_pad_is_found_without_a_selector_and_unknown_pads_get_generic_names():
    queue = EventQueue()
    backend = ReplayBackend(DATA / "sixaxis.txt", speed=0)
    with HidSource(queue, "*", backend=backend, profiles=[]) as src:
        events = drain_until(queue, lambda ev: any(e.control == "button_17" for e in ev), src)
    assert {"x", "y", "z", "rz", "button_15", "button_17"} <= {e.control for e in events}
    assert {e.device for e in events} == {"Sony PLAYSTATION(R)3 Controller"}


def test_unplug_marks_lost_holds_values_and_reconnects():
    queue = EventQueue()
    backend = ReplayBackend(DATA / "dualshock4.txt", speed=0, loop=True)
    src = HidSource(queue, "054c:09cc", backend=backend)
    src.reconnect_interval = 0.01
    with src:
        assert src.wait_status("connected")
        drain_until(queue, lambda ev: any(e.control == "touchpad" for e in ev), src)
        backend.unplug()
        assert src.wait_status("lost") and src.wait_losses(1)
        held = dict(src.model.values)
        queue.drain()
        assert not queue.wait(0.05)        # several reconnect attempts, and not one event
        assert src.alive and src.model.values == held and src.status == "lost"
        assert "unplugged" in src.message or "no HID pad" in src.message
        backend.replug()
        assert src.wait_status("connected")
        again = drain_until(queue, lambda ev: any(e.control == "cross" for e in ev), src)
        assert any(e.control == "cross" for e in again)
        assert src.losses == 1 and src.model.values.keys() == held.keys()


def test_no_pad_gives_one_clear_line_and_keeps_trying():
    src = HidSource(EventQueue(), "054c:09cc", backend=ReplayBackend(DATA / "saitek.txt"))
    src.reconnect_interval = 0.01
    with src:
        assert src.wait_message()
        assert src.status == "connecting"
        assert src.message == "no HID pad matching 054c:09cc: 1 HID device(s) seen"
        assert src.alive


def test_real_hidapi_path_on_a_machine_without_hidraw_says_so():
    src = HidSource(EventQueue(), "*")  # the real hidapi backend
    src.reconnect_interval = 0.01
    with src:
        assert src.wait_message() and src.status == "connecting"
        assert src.message.startswith("no HID pad matching any game pad")
        assert "\n" not in src.message and src.alive


def test_selector_parsing():
    assert PadSelector.parse("054c:09cc") == PadSelector(0x054C, 0x09CC)
    assert PadSelector.parse("054c:09cc?serial=AB").serial == "AB"
    assert PadSelector.parse("*?index=1").index == 1
    assert PadSelector.parse("path=/dev/hidraw3").path == b"/dev/hidraw3"
    with pytest.raises(UserError, match="expected VID:PID"):
        PadSelector.parse("dualshock")
