"""OSC over loopback UDP drives the face: the /puppeteer/ address space and a free address."""

import pytest
from pythonosc.udp_client import SimpleUDPClient

from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.osc.addresses import direct_target
from puppeteer.inputs.osc.server import OscSource


def test_direct_addresses_and_a_routed_free_address(face_driver):
    driver = face_driver({("osc", "/1/fader1"): "orbicularis_oris"})
    state: FaceState = driver.state
    queue = EventQueue()
    with OscSource(queue, port=0) as src:
        assert src.bound.wait(2.0)
        client = SimpleUDPClient(*src.address)
        client.send_message("/puppeteer/muscle/zygomatic_major_right", 0.7)
        client.send_message("/puppeteer/jaw", 0.4)
        client.send_message("/puppeteer/gaze", [-0.5, 0.25])
        client.send_message("/puppeteer/muscle/no_such_muscle", 1.0)
        client.send_message("/1/fader1", 0.9)
        seen, unknown = 0, 0
        while seen < 6 and queue.wait(2.0):
            events = queue.drain()
            seen += len(events)
            for e in events:
                routed = direct_target(e.control, e.raw)
                if routed:
                    try:
                        state.set(*routed)
                    except Exception:
                        unknown += 1
            driver.apply(events)
    assert state.get("zygomatic_major_right") == pytest.approx(0.7)
    assert state.get("jaw_open") == pytest.approx(0.4)
    assert (state.get("gaze_x"), state.get("gaze_y")) == pytest.approx((-0.5, 0.25))
    assert state.get("orbicularis_oris") == pytest.approx(0.9)
    assert unknown == 1
