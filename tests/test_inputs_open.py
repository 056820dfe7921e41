"""open_source(url, queue): the scheme table, option parsing and its one-line errors, and a
simulated controller driven by a script through the real adapter."""

import pytest

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.inputs import open as opener
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.midi.backend import SIM
from puppeteer.inputs.midi.simsource import SimulatedMidiSource
from puppeteer.inputs.midi.source import MidiSource
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.loader import parse_mapping
from puppeteer.mapping.space import mapping_space


def test_midi_urls():
    src = opener.open_source("midi:nanoKONTROL2*?feedback=0&backend=sim", EventQueue())
    assert isinstance(src, MidiSource)
    assert (src.selector, src.feedback, src.backend_name) == ("nanoKONTROL2*", False, SIM)
    assert opener.open_source("midi:", EventQueue()).selector == ""


@pytest.mark.parametrize("url, words", [
    ("nanokontrol2", ["not an input URL", "midi:"]),
    ("hdmi:1", ["unknown input scheme 'hdmi'", "sim:<profile>"]),
    ("midi:x?feedback=maybe", ["bad value 'maybe'", "feedback"]),
    ("midi:x?colour=red", ["unknown option 'colour'", "midi:[profile"]),
    ("sim:nanokontrl2", ["unknown device profile", "did you mean nanokontrol2"]),
    ("sim:nanokontrol2?pattern=zigzag", ["unknown pattern 'zigzag'", "sweep"]),
    ("sim:nanokontrol2?pattern=script", ["needs a file"]),
    ("sim:nanokontrol2?rate=-1", ["must be positive"]),
])
def test_bad_urls_are_one_line(url, words):
    with pytest.raises(UserError) as exc:
        opener.open_source(url, EventQueue())
    message = str(exc.value)
    assert "\n" not in message and all(w in message for w in words)


def test_other_kinds_can_register_schemes_and_simulators(monkeypatch):
    made = []
    monkeypatch.setitem(opener.SCHEMES, "toy", (lambda rest, opts, q: made.append((rest, opts)) or "toy-source", "toy:<n>"))
    monkeypatch.setitem(opener.SIMULATORS, "gamepad", (lambda rest, opts, q: "pad-source", "sim:gamepad"))
    assert opener.open_source("toy:3?a=1", EventQueue()) == "toy-source" and made == [("3", {"a": "1"})]
    assert opener.open_source("sim:gamepad", EventQueue()) == "pad-source"
    assert "toy:<n>" in opener.forms()


def test_a_scripted_simulated_nanokontrol2_moves_the_face(sim, tmp_path):
    script = tmp_path / "moves.txt"
    script.write_text("# fader 1 up in three steps, then raw bytes for fader 2\n"
                      "0.00 fader1 0.0\n0.01 fader1 0.5\n0.02 fader1 1.0\n0.03 B0 01 40\n")
    queue = EventQueue()
    src = opener.open_source(f"sim:nanokontrol2?pattern=script&script={script}&speed=10", queue)
    assert isinstance(src, SimulatedMidiSource)
    engine = MappingEngine(FaceState(mapping_space()), parse_mapping(
        'device = "nanokontrol2"\n[[map]]\ncontrol = "fader1"\ntarget = "jaw_open"\n'
        '[[map]]\ncontrol = "fader2"\ntarget = "mentalis"\n'))
    with src:
        assert src.player.done.wait(3.0)
        events = []
        while len(events) < 4 and queue.wait(3.0):
            events += queue.drain()
    engine.step(events, 1.0)
    assert engine.state.get("jaw_open") == 1.0
    assert engine.state.get("mentalis") == pytest.approx(0x40 / 127)
    assert not src.device.plugged                              # stopping unplugs the simulated device


def test_script_errors_name_file_and_line(tmp_path):
    from puppeteer.inputs import profiles
    from puppeteer.inputs.midi.simulate import script
    path = tmp_path / "bad.txt"
    path.write_text("0.0 fader1 0.5\nsoon fader1 1\n")
    with pytest.raises(UserError, match=rf"{path}:2:"):
        script(path, profiles.get("nanokontrol2"))
    path.write_text("0.0 fadr1 0.5\n")
    with pytest.raises(UserError, match=r":1: .*did you mean fader1"):
        script(path, profiles.get("nanokontrol2"))
