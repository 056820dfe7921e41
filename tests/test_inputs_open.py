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
    ("sim:nanokontrol2?rate=-1", ["bad value '-1'", "'rate'", "above 0"]),
    ("sim:nanokontrol2?rate=nan", ["bad value 'nan'", "'rate'"]),
    ("sim:nanokontrol2?rate=5&rate=6", ["'rate' given twice", "'5' and '6'"]),
    ("hid:054c:09cc?deadzone=0.1", ["unknown option 'deadzone' in 'hid:054c:09cc?deadzone=0.1'", "index, serial"]),
    ("hid:054c:09cc?index=-1", ["bad value '-1'", "'index'"]),
    ("hidreplay:x.txt?sped=2", ["unknown option 'sped'", "did you mean speed"]),
    ("hidreplay:x.txt?speed=inf", ["bad value 'inf'", "'speed'"]),
    ("serial:/dev/ttyACM0?bauds=9600", ["unknown option 'bauds'", "did you mean baud"]),
    ("serial:/dev/ttyACM0?range=0,1,2", ["bad value '0,1,2'", "low,high"]),
    ("serial:/dev/ttyACM0?range=5,5", ["range 5,5 is empty"]),
    ("serial:/dev/ttyACM0?protocol=midi", ["unknown protocol 'midi'", "deej, firmata, framed, numbers"]),
    ("sim:sliders?chanels=4", ["unknown option 'chanels'", "did you mean channels"]),
    ("sim:gamepad?speeed=2", ["unknown option 'speeed'", "recording, speed"]),
    ("osc:9000?hots=0.0.0.0", ["unknown option 'hots'", "valid: host"]),
    ("osc:9000?host=127.0.0.1&host=0.0.0.0", ["'host' given twice"]),
    ("osc:9000?host=0", ["OSC host '0' is ambiguous", "host=0.0.0.0"]),
    ("osc:9000?host=", ["OSC host '' is ambiguous"]),
    ("osc:9000?host=example.org", ["not an IP address"]),
    ("midifile:x.mid?loop=2", ["bad value '2'", "'loop'"]),
    ("midifile:x.mid?prot=a", ["unknown option 'prot'", "did you mean port"]),
])
def test_bad_urls_are_one_line(url, words):
    with pytest.raises(UserError) as exc:
        opener.open_source(url, EventQueue())
    message = str(exc.value)
    assert "\n" not in message and all(w in message for w in words)


def test_other_kinds_can_register_schemes_and_simulators(monkeypatch):
    from puppeteer.inputs.url import Option, Scheme
    made = []
    monkeypatch.setitem(opener.SCHEMES, "toy", Scheme(lambda rest, opts, q: made.append((rest, opts)) or "toy-source",
                                                      "toy:<n>", {"a": Option("integer", 0), "b": Option("flag", False)}))
    monkeypatch.setitem(opener.SIMULATORS, "gamepad", Scheme(lambda rest, opts, q: "pad-source", "sim:gamepad"))
    assert opener.open_source("toy:3?a=1", EventQueue()) == "toy-source" and made == [("3", {"a": 1, "b": False})]
    assert opener.open_source("sim:gamepad", EventQueue()) == "pad-source"
    assert "toy:<n>" in opener.forms()
    with pytest.raises(UserError, match="unknown option 'c' in 'toy:3\\?c=1'.* valid: a, b"):
        opener.open_source("toy:3?c=1", EventQueue())
    with pytest.raises(UserError, match="this scheme takes no options"):
        opener.open_source("sim:gamepad?x=1", EventQueue())


def test_every_scheme_reads_its_options_typed():
    """The one option parser hands each opener typed values (not text): numbers, flags, pairs."""
    from puppeteer.inputs.url import read_options, split_url
    for url, key, value in [("hidreplay:f.txt?speed=0&loop=yes", "loop", True),
                            ("hidreplay:f.txt?speed=0.5", "speed", 0.5),
                            ("serial:/dev/x?range=0,1023&channels=5", "range", (0.0, 1023.0)),
                            ("serial:/dev/x?channels=5", "channels", 5),
                            ("osc:9000?host=::", "host", "::"),
                            ("midifile:a.mid?speed=2", "speed", 2.0)]:
        parsed = opener.parse(url)
        assert parsed.options[key] == value, url
    split = split_url("hid:054c:09cc?serial=A&index=2")
    assert (split.base, split.pairs) == ("hid:054c:09cc", (("serial", "A"), ("index", "2")))
    assert read_options(split.pairs, opener.SCHEMES["hid"].options, split.url) == {"serial": "A", "index": 2}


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
