"""Source URLs for HID: replayed takes and the simulated game pad."""

from pathlib import Path

import pytest

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.open import open_source


def open_replay(spec, queue):
    return open_source(f"hidreplay:{spec}", queue)


def open_osc(spec, queue):
    return open_source(f"osc:{spec}", queue)

DATA = Path(__file__).parent / "data" / "hid"


def test_hidreplay_url_replays_a_take():
    queue = EventQueue()
    with open_replay(f"{DATA / 'saitek.txt'}?speed=0&pad=06a3:ff0d", queue) as src:
        assert queue.wait(2.0)
        assert src.wait_status("connected") and src.model.profile.name == "saitek-pad"


def test_sim_gamepad_loops_the_shipped_demo_take():
    queue = EventQueue()
    seen = set()
    with open_source("sim:gamepad?speed=20", queue) as src:
        while not {"left_stick_x", "right_trigger", "cross", "dpad_left"} <= seen and queue.wait(2.0):
            seen.update(src.model.name_of(e.control) for e in queue.drain() if e.value > 0.6)
        assert src.model.profile.name == "dualshock4"
    assert {"left_stick_x", "right_trigger", "cross", "dpad_left"} <= seen


@pytest.mark.parametrize("call, problem", [
    (lambda: open_replay("?speed=1", EventQueue()), "needs a file"),
    (lambda: open_replay(f"{DATA / 'saitek.txt'}?speed=quick", EventQueue()), "bad value 'quick' for option 'speed'"),
    (lambda: open_osc("ninethousand", EventQueue()), "bad OSC port"),
    (lambda: open_osc("70000", EventQueue()), "outside"),
])
def test_bad_urls(call, problem):
    with pytest.raises(UserError, match=problem):
        call()


def test_osc_url_defaults_to_loopback():
    assert open_osc("9001", EventQueue()).host == "127.0.0.1"
    assert open_osc("9001?host=0.0.0.0", EventQueue()).host == "0.0.0.0"
    assert open_osc("9001?host=::", EventQueue()).host == "::"
    assert open_osc("9001?host=localhost", EventQueue()).host == "127.0.0.1"
    with pytest.raises(UserError, match="ambiguous"):
        open_osc("9001?host=0", EventQueue())


def test_simulate_gamepad_command_maps_the_demo_take(capsys):
    from puppeteer.cli.main import main
    assert main(["simulate", "gamepad", "--seconds", "1.5", "--fps", "10"]) == 0
    out = capsys.readouterr().out
    assert "simulating Sony DualShock 4" in out and "gaze_x=" in out and "bad frames: none" in out


def test_devices_command_says_why_there_are_no_pads(capsys):
    from puppeteer.cli.main import main
    assert main(["devices"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any(line.startswith("HID: no game pads (") for line in lines)


def test_hid_lister_on_the_replay_backend_names_profile_and_url():
    from puppeteer.inputs.hid.listing import list_hid
    from puppeteer.inputs.hid.replay import ReplayBackend
    (found,) = list_hid(ReplayBackend(DATA / "dualshock4.txt"))
    assert (found.kind, found.profile, found.url) == ("hid", "dualshock4", "hid:054c:09cc")


def test_default_pad_mapping_loads():
    from puppeteer import resources
    from puppeteer.mapping.loader import load_mapping
    from puppeteer.mapping.space import mapping_space
    mapping = load_mapping(resources.config_path("mappings", "dualshock4.toml"), mapping_space())
    assert mapping.device == "dualshock4" and len(mapping.bindings) >= 10
