"""A replayed DualShock 4 moves face controls through the real adapter code path."""

from pathlib import Path

import pytest

from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.hid.adapter import HidSource
from puppeteer.inputs.hid.replay import ReplayBackend

DATA = Path(__file__).parent / "data" / "hid"


def test_right_trigger_smiles_and_left_stick_looks(face_driver):
    driver = face_driver({("dualshock4", "right_trigger"): "zygomatic_major_left",
                          ("dualshock4", "left_stick_x"): "gaze_x",
                          ("dualshock4", "cross"): "blink"})
    queue = EventQueue()
    assert driver.state.get("zygomatic_major_left") == 0.0
    levels, gaze, blinks = [], [], []
    with HidSource(queue, "054c:09cc", backend=ReplayBackend(DATA / "dualshock4.txt", speed=0)):
        while not (levels and max(levels) == 1.0 and max(blinks) == 1.0) and queue.wait(1.0):
            for event in queue.drain():   # one at a time: the face state after every event
                driver.apply([event])
                levels.append(driver.state.get("zygomatic_major_left"))
                gaze.append(driver.state.get("gaze_x"))
                blinks.append(driver.state.get("blink"))
    assert max(levels) == pytest.approx(1.0)   # R2 fully pressed in the recording
    assert max(gaze) == pytest.approx(1.0)     # left stick pushed fully right
    assert max(blinks) == 1.0 and driver.unknown == 0
