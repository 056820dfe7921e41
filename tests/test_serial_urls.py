"""Source URLs for serial boxes and the simulated slider box."""

import pytest

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.open import open_source


def open_serial(spec, queue):
    return open_source(f"serial:{spec}", queue)


def test_port_urls_take_options_and_profiles():
    src = open_serial("/dev/ttyUSB1?baud=57600&protocol=numbers&range=-1,1&channels=3", EventQueue())
    assert (src.port, src.profile.baud, src.profile.protocol) == ("/dev/ttyUSB1", 57600, "numbers")
    assert (src.profile.low, src.profile.high, src.profile.channels) == (-1.0, 1.0, 3)
    boxed = open_serial("/dev/ttyACM0?profile=sliderbox8", EventQueue())
    assert boxed.profile.protocol == "framed" and boxed.name == "sliderbox8"
    found = open_serial("sliderbox8?serial=A1", EventQueue())
    assert found.port is None and found.serial_number == "A1"
    assert open_serial("socket://localhost:7000?baud=9600", EventQueue()).port == "socket://localhost:7000"


@pytest.mark.parametrize("spec, problem", [
    ("", "needs a port"),
    ("/dev/ttyACM0?protocol=midi", "unknown protocol 'midi'"),
    ("/dev/ttyACM0?baud=fast", "bad value 'fast' for option 'baud'"),
    ("/dev/ttyACM0?profile=nope", "unknown serial device profile 'nope'"),
])
def test_bad_urls_are_one_line_user_errors(spec, problem):
    with pytest.raises(UserError, match=problem):
        open_serial(spec, EventQueue())


def test_sim_sliders_sweeps_through_the_adapter():
    queue = EventQueue()
    src = open_source("sim:sliders?pattern=sweep&rate=200&protocol=deej", queue)
    seen = {}
    with src:
        while len(seen) < 8 and queue.wait(2.0):
            seen.update({src.name_of(e.control): e.value for e in queue.drain()})
        assert src.device_path == src.simulator.path
    assert set(seen) == {f"slider{i}" for i in range(1, 9)}
    assert not src.simulator.plugged  # stopped with its source


def test_simulate_sliders_command_maps_the_sweep(capsys):
    from puppeteer.cli.main import main
    assert main(["simulate", "sliders", "--seconds", "2.5", "--fps", "4", "--rate", "100"]) == 0
    out = capsys.readouterr().out
    assert "simulating 8-slider serial box on /" in out and "jaw_open=" in out


def test_default_slider_mapping_loads():
    from puppeteer import resources
    from puppeteer.mapping.loader import load_mapping
    from puppeteer.mapping.space import mapping_space
    mapping = load_mapping(resources.config_path("mappings", "sliderbox8.toml"), mapping_space())
    assert mapping.device == "sliderbox8" and len(mapping.bindings) == 8
