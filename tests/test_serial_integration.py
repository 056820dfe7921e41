"""A simulated 8-slider box on a pty, opened by path like /dev/ttyACM0, moves the face through
the mapping layer (face state, solved mesh, offscreen frame), and holds it while the box is
unplugged."""

import pytest

from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.open import open_source
from puppeteer.inputs.serial.simulator import SliderBoxSimulator
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.space import mapping_space

from face_support import assert_mesh_and_frame_move

MAPPING = """
title = "slider test rig"
device = "sliderbox8"

[[map]]
control = "slider1"
target = "jaw_open"

[[map]]
control = "slider2"
targets = ["frontalis_inner_left", "frontalis_inner_right"]
"""


def settle(engine, queue, target, wanted, clock, timeout=2.0):
    while abs(engine.state.get(target) - wanted) > 1e-3:
        if not queue.wait(timeout):
            break
        clock[0] += 0.02
        engine.step(queue.drain(), clock[0])
    return engine.state.get(target)


def test_sliders_drive_the_face_through_junk_and_an_unplug(tmp_path):
    (tmp_path / "box.toml").write_text(MAPPING)
    engine = MappingEngine(FaceState(mapping_space()))
    engine.load(tmp_path / "box.toml")
    queue, clock = EventQueue(), [0.0]
    with SliderBoxSimulator(pattern=None) as box:
        source = open_source(f"serial:{box.path}?profile=sliderbox8", queue)
        source.reconnect_interval = 0.01
        engine.attach(source)
        with source:
            assert source.wait_status("connected")
            box.send([0.6, 0.3] + [0.0] * 6)
            assert settle(engine, queue, "jaw_open", 0.6, clock) == pytest.approx(0.6, abs=1e-3)
            assert engine.state.get("frontalis_inner_right") == pytest.approx(0.3, abs=1e-3)
            assert_mesh_and_frame_move(engine.state)
            box.write(b"\xa5\x08\x00garbage\n" * 3)
            box.send([0.5, 0.3] + [0.0] * 6)        # the line recovers after the junk
            assert settle(engine, queue, "jaw_open", 0.5, clock) == pytest.approx(0.5, abs=1e-3)
            assert sum(source.bad.values()) > 0
            box.unplug()
            assert source.wait_losses(1)
            clock[0] += 1.0
            engine.step(queue.drain(), clock[0])
            assert engine.state.get("jaw_open") == pytest.approx(0.5, abs=1e-3)  # on_lost = hold
            box.replug()
            assert source.wait_status("connected")
            box.send([0.2, 0.3] + [0.0] * 6)
            assert settle(engine, queue, "jaw_open", 0.2, clock) == pytest.approx(0.2, abs=1e-3)
