"""A replayed DualShock 4, opened by URL, moves the face through the mapping layer: face state,
solved mesh and offscreen frame."""

from pathlib import Path

import pytest

from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.open import open_source
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.space import mapping_space

from face_support import assert_mesh_and_frame_move

DATA = Path(__file__).parent / "data" / "hid"

MAPPING = """
title = "pad test rig"
device = "dualshock4"

[[map]]
control = "right_trigger"          # a friendly name from devices/dualshock4.toml
target = "zygomatic_major_left"

[[map]]
control = "left_stick_x"
target = "gaze_x"

[[map]]
control = "cross"
target = "blink"
"""


def test_right_trigger_smiles_stick_looks_cross_blinks(tmp_path):
    (tmp_path / "pad.toml").write_text(MAPPING)
    engine = MappingEngine(FaceState(mapping_space()))
    engine.load(tmp_path / "pad.toml")
    state = engine.state
    queue = EventQueue()
    source = open_source(f"hidreplay:{DATA / 'dualshock4.txt'}?speed=0&pad=054c:09cc", queue)
    engine.attach(source)
    smile, gaze, blink = [], [], []
    smiling = None
    with source:
        now = 0.0
        while not (smile and max(smile) == 1.0 and max(blink) == 1.0) and queue.wait(2.0):
            for event in queue.drain():   # one frame per event: the face after every change
                now += 0.01
                engine.step([event], now)
                smile.append(state.get("zygomatic_major_left"))
                if smiling is None and smile[-1] == 1.0:
                    smiling = state.copy()   # R2 held: the moment to look at the mesh
                gaze.append(state.get("gaze_x"))
                blink.append(state.get("blink"))
    assert smile[0] == 0.0 and max(smile) == pytest.approx(1.0)   # R2 fully pressed in the take
    assert max(gaze) == pytest.approx(1.0)                          # left stick fully right
    assert max(blink) == 1.0
    assert engine.stats["writes"] > 0
    smile_only = FaceState(state.space)
    smile_only.set("zygomatic_major_left", smiling.get("zygomatic_major_left"))
    assert assert_mesh_and_frame_move(smile_only) > 20
