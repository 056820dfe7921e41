"""A simulated 8-slider box on a pty moves face controls, survives junk and an unplug."""

import pytest

from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.serial.adapter import SerialSource
from puppeteer.inputs.serial.profile import get
from puppeteer.inputs.serial.simulator import SliderBoxSimulator


def run_until(queue, driver, target, wanted, timeout=2.0):
    while abs(driver.state.get(target) - wanted) > 1e-3:
        if not queue.wait(timeout):
            break
        driver.apply(queue.drain())
    return driver.state.get(target)


def test_slider_drives_the_jaw_through_unplug_and_junk(face_driver):
    driver = face_driver({("sliderbox8", "slider1"): "jaw_open",
                          ("sliderbox8", "slider2"): "frontalis_inner_left"})
    queue = EventQueue()
    with SliderBoxSimulator(pattern=None) as box:
        src = SerialSource(queue, box.path, get("sliderbox8"))
        src.reconnect_interval = 0.01
        with src:
            assert src.wait_status("connected")
            box.send([0.6, 0.3] + [0.0] * 6)
            assert run_until(queue, driver, "jaw_open", 0.6) == pytest.approx(0.6, abs=1e-3)
            assert driver.state.get("frontalis_inner_left") == pytest.approx(0.3, abs=1e-3)
            box.write(b"\xa5\x08\x00garbage\n" * 3)
            box.unplug()
            assert src.wait_losses(1)
            assert driver.state.get("jaw_open") == pytest.approx(0.6, abs=1e-3)  # held
            box.replug()
            assert src.wait_status("connected")
            box.send([0.2, 0.3] + [0.0] * 6)
            assert run_until(queue, driver, "jaw_open", 0.2) == pytest.approx(0.2, abs=1e-3)
