"""OSC over loopback UDP drives the face: a free address through the mapping layer, and the
/puppeteer/ address space straight to its targets; the solved mesh and the frame follow."""

import pytest
from pythonosc.udp_client import SimpleUDPClient

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.open import open_source
from puppeteer.inputs.osc.addresses import direct_target
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.space import mapping_space

from face_support import assert_mesh_and_frame_move

MAPPING = """
title = "TouchOSC test layout"
device = "osc"

[[map]]
control = "/1/fader1"
target = "orbicularis_oris"

[[map]]
control = "/1/xy1#1"
target = "jaw_open"
"""


def test_free_addresses_map_and_puppeteer_addresses_drive_directly(tmp_path):
    (tmp_path / "osc.toml").write_text(MAPPING)
    engine = MappingEngine(FaceState(mapping_space()))
    engine.load(tmp_path / "osc.toml")
    state, queue = engine.state, EventQueue()
    unknown = 0
    with open_source("osc:0", queue) as src:
        assert src.bound.wait(2.0)
        client = SimpleUDPClient(*src.address)
        client.send_message("/1/fader1", 0.9)
        client.send_message("/1/xy1", [0.1, 0.35])
        client.send_message("/puppeteer/muscle/zygomatic_major_right", 0.7)
        client.send_message("/puppeteer/gaze", [-0.5, 0.25])
        client.send_message("/puppeteer/muscle/no_such_muscle", 1.0)
        seen, now = 0, 0.0
        while seen < 7 and queue.wait(2.0):
            events = queue.drain()
            seen += len(events)
            now += 0.02
            engine.step(events, now)
            for e in events:
                routed = direct_target(e.control, e.raw)
                if routed:
                    try:
                        state.set(*routed)
                    except UserError:
                        unknown += 1
    assert state.get("orbicularis_oris") == pytest.approx(0.9)
    assert state.get("jaw_open") == pytest.approx(0.35)
    assert state.get("zygomatic_major_right") == pytest.approx(0.7)
    assert (state.get("gaze_x"), state.get("gaze_y")) == pytest.approx((-0.5, 0.25))
    assert unknown == 1
    assert_mesh_and_frame_move(state)
