"""One resolver says what device a URL is and which mapping it gets: a simulated DualShock 4 (the
hidapi-shaped replay backend playing the shipped demo take) moves the face as
configs/mappings/dualshock4.toml says through ``live`` without a show, a show's ``[[device]]``
without ``mapping`` and ``record --input hidreplay:FILE`` without ``--mapping``; a device that
nothing maps is told once, with what to do."""

from __future__ import annotations

import logging

import pytest

from puppeteer import resources
from puppeteer.inputs.resolve import no_mapping_line, resolve

DEMO = resources.device_path("recordings", "dualshock4-demo.txt")
DS4_MAPPING = resources.config_path("mappings", "dualshock4.toml")
DS4_TITLE = "DualShock 4 face rig"
SPEED = 4.0                   # the 4 s demo in 1 s: sticks, triggers and cross all move
# what dualshock4.toml maps: R2 -> smile (both sides), L2 -> jaw, left stick -> gaze, cross -> blink
MOVED = ("zygomatic_major_left", "zygomatic_major_right", "jaw_open", "gaze_x", "blink")
UNMAPPED = ("mentalis", "buccinator_left", "levator_labii_superioris_left")   # nothing on the pad drives these


@pytest.mark.parametrize("url, profile, mapping", [
    ("hid:054c:09cc", "dualshock4", "dualshock4.toml"),                     # by VID:PID
    ("hid:054c:05c4?serial=AB", "dualshock4", "dualshock4.toml"),
    (f"hidreplay:{DEMO}", "dualshock4", "dualshock4.toml"),                  # by the file's I: line
    (f"hidreplay:{DEMO}?pad=06a3:ff0d", "saitek-pad", "saitek-pad.toml"),   # pad= says otherwise
    ("sim:gamepad", "dualshock4", "dualshock4.toml"),                        # the demo take's I: line
    ("sim:sliders?protocol=deej", "sliderbox8", "sliderbox8.toml"),
    ("serial:sliderbox8", "sliderbox8", "sliderbox8.toml"),
    ("serial:/dev/ttyACM0?profile=sliderbox8", "sliderbox8", "sliderbox8.toml"),
    ("sim:nanokontrol2", "nanokontrol2", "nanokontrol2.toml"),
    ("midi:nanokontrol2", "nanokontrol2", "nanokontrol2.toml"),              # by profile name
    ("midi:nanoKONTROL2 MIDI 1", "nanokontrol2", "nanokontrol2.toml"),       # by port name
])
def test_each_kind_says_what_device_a_url_is(url, profile, mapping):
    device = resolve(url)
    assert device.profile is not None and device.profile.name == profile
    assert device.mapping == resources.config_path("mappings", mapping)


@pytest.mark.parametrize("url", ["hid:*", "hid:1234:5678", "osc:9000", "serial:/dev/ttyUSB0", "midi:",
                                 "midi:Some Synth"])
def test_unknown_devices_have_no_profile_and_say_what_to_do(url):
    device = resolve(url)
    assert device.profile is None and device.mapping is None
    line = no_mapping_line(device, "run with --mapping FILE")
    assert line.startswith(f"no mapping for {url!r}") and "run with --mapping FILE" in line and "\n" not in line


def test_the_osc_label_keeps_its_host():
    assert resolve("osc:9000?host=0.0.0.0").label == "osc:9000?host=0.0.0.0"
    assert resolve("hid:054c:09cc?serial=AB").label == "hid:054c:09cc"


def test_a_midi_file_resolves_by_its_track_port(tmp_path):
    import mido
    mid = mido.MidiFile()
    track = mido.MidiTrack([mido.MetaMessage("track_name", name="nanoKONTROL2 MIDI 1"),
                            mido.Message("control_change", control=0, value=64, time=10)])
    mid.tracks.append(track)
    mid.save(tmp_path / "t.mid")
    assert resolve(f"midifile:{tmp_path / 't.mid'}").profile.name == "nanokontrol2"
    assert resolve(f"midifile:{tmp_path / 't.mid'}?port=Some%20Synth").profile is None


# -- the DualShock 4 through the commands -------------------------------------------------------
class LevelLog:
    """A frame hook keeping the levels of the app's face state after every frame."""

    def __init__(self, app) -> None:
        self.app, self.frames = app, []

    def on_frame(self, frame) -> None:
        self.frames.append({t: self.app.state.get(t) for t in MOVED + UNMAPPED})

    def close(self) -> None:
        pass

    def peak(self, target: str) -> float:
        return max(abs(f[target]) for f in self.frames)


def _watch_live(monkeypatch) -> list:
    """Run ``LiveApp`` as the CLI does, with a LevelLog on its loop; returns [(app, log)]."""
    from puppeteer.app import live as live_module
    original = live_module.LiveApp.run
    seen = []

    def run(self, frames=None, screenshot=None):
        log = LevelLog(self)
        self.loop.hooks.append(log)
        seen.append((self, log))
        return original(self, frames, screenshot)

    monkeypatch.setattr(live_module.LiveApp, "run", run)
    return seen


def _replay_for_hidapi(monkeypatch) -> None:
    """hidapi's place taken by the replay backend playing the demo take (the same adapter code
    enumerates, opens and reads it as it would a plugged-in pad)."""
    from puppeteer.inputs.hid import adapter, listing
    from puppeteer.inputs.hid.replay import ReplayBackend
    for module in (adapter, listing):
        monkeypatch.setattr(module, "HidapiBackend", lambda: ReplayBackend(DEMO, speed=SPEED, loop=True))


def assert_moves_as_the_ds4_mapping_says(app, log) -> None:
    assert app.engine.mapping is not None and app.engine.mapping.title == DS4_TITLE
    assert log.peak("zygomatic_major_left") > 0.5 and log.peak("jaw_open") > 0.3     # R2 smiles, L2 opens
    assert log.peak("gaze_x") > 0.3 and log.peak("blink") > 0.5                      # stick looks, cross blinks
    both = [(f["zygomatic_major_left"], f["zygomatic_major_right"]) for f in log.frames]
    assert all(left == pytest.approx(right) for left, right in both)                 # one trigger, both sides
    assert all(log.peak(t) == 0.0 for t in UNMAPPED)


LIVE = ["--offscreen", "--frames", "75", "--fps", "60", "--size", "64x64", "--msaa", "0"]


def test_live_without_a_show_maps_a_detected_dualshock4(monkeypatch, capsys):
    from puppeteer.cli.main import main
    from puppeteer.inputs import discover
    _replay_for_hidapi(monkeypatch)
    monkeypatch.setattr(discover, "LISTERS", {"hid": discover.LISTERS["hid"]})
    seen = _watch_live(monkeypatch)
    assert main(["live", *LIVE]) == 0
    (app, log), = seen
    assert app.show.devices[0].url == "hid:054c:09cc" and app.show.devices[0].mapping == DS4_MAPPING
    assert_moves_as_the_ds4_mapping_says(app, log)
    assert "no mapping" not in capsys.readouterr().err


def test_a_show_device_without_mapping_gets_the_dualshock4_mapping(tmp_path, monkeypatch):
    from puppeteer.cli.main import main
    show = tmp_path / "pad.toml"
    show.write_text(f'[[device]]\nurl = "hidreplay:{DEMO}?speed={SPEED:g}&loop=1"\n[blink]\nauto = false\n')
    seen = _watch_live(monkeypatch)
    assert main(["live", "--config", str(show), *LIVE]) == 0
    (app, log), = seen
    assert app.show.devices[0].mapping == DS4_MAPPING and app.show.devices[0].unmapped is None
    assert_moves_as_the_ds4_mapping_says(app, log)


def test_record_from_a_hid_recording_without_mapping_uses_the_dualshock4_mapping(tmp_path, capsys):
    from puppeteer.cli.main import main
    from puppeteer.takes.reader import load_take
    out = tmp_path / "pad.take"
    assert main(["record", "--out", str(out), "--input", f"hidreplay:{DEMO}?speed={SPEED:g}&loop=1",
                 "--duration", "1.2", "--fps", "30", "--quiet"]) == 0
    take = load_take(out)
    assert take.complete and take.header["mapping"]["title"] == DS4_TITLE
    assert take.column("zygomatic_major_left").max() > 0.5 and take.column("jaw_open").max() > 0.3
    assert abs(take.column("gaze_x")).max() > 0.3 and take.column("blink").max() > 0.5
    assert (take.column("zygomatic_major_left") == pytest.approx(take.column("zygomatic_major_right")))
    assert "no mapping" not in capsys.readouterr().err


def test_a_device_nothing_maps_is_told_once_on_the_overlay_and_in_the_log(tmp_path, monkeypatch, caplog, sim):
    from puppeteer.cli.main import main
    show = tmp_path / "synth.toml"
    show.write_text('[[device]]\nurl = "midi:Some Synth?backend=sim"\n[blink]\nauto = false\n')
    sim.plug("Some Synth")        # plugged in: the fixed-length run need not wait 5 s for it to appear
    seen = _watch_live(monkeypatch)
    with caplog.at_level(logging.WARNING, logger="puppeteer.live"):
        assert main(["live", "--config", str(show), *LIVE[:2], "12", *LIVE[3:]]) == 0
    (app, _), = seen
    line = ("no mapping for 'midi:Some Synth?backend=sim' (no device profile in devices/ knows it): "
            'add mapping = "FILE.toml" to its [[device]] in synth.toml; it will not move the face')
    assert [r.getMessage() for r in caplog.records].count(line) == 1
    assert app.show.devices[0].unmapped == line


def test_the_unmapped_line_is_on_the_overlay_until_the_show_maps_the_device(tmp_path, sim):
    from puppeteer.app.devices import DeviceSet
    from puppeteer.app.messages import Messages
    from puppeteer.app.show import load_show
    from puppeteer.inputs.events import EventQueue
    from puppeteer.mapping.engine import MappingEngine
    from puppeteer.face.controls import FaceState
    from puppeteer.mapping.space import mapping_space
    show = tmp_path / "s.toml"
    show.write_text('[[device]]\nurl = "midi:Some Synth?backend=sim"\n')
    messages = Messages()
    devices = DeviceSet(EventQueue(), MappingEngine(FaceState(mapping_space())), messages)
    devices.open(load_show(show).devices)
    try:
        (shown,) = [m for m in messages.lines() if m.text.startswith("no mapping for")]
        assert shown.level == "warning" and shown.until is None        # stays until it is fixed
        show.write_text('[[device]]\nurl = "midi:Some Synth?backend=sim"\nmapping = "nanokontrol2.toml"\n')
        devices.replace(load_show(show).devices)
        assert not [m for m in messages.lines() if m.text.startswith("no mapping for")]
    finally:
        devices.close()


def test_record_says_the_one_line_and_still_records_raw_events(tmp_path, capsys, sim):
    from puppeteer.cli.main import main
    from puppeteer.takes.reader import load_take
    out = tmp_path / "synth.take"
    assert main(["record", "--out", str(out), "--input", "osc:0", "--duration", "0.2", "--fps", "20",
                 "--quiet"]) == 0
    err = capsys.readouterr().err
    assert err.count("no mapping for 'osc:0'") == 1 and "run with --mapping FILE" in err
    assert load_take(out).complete


def test_an_osc_port_open_to_the_network_is_said_with_its_address(tmp_path, monkeypatch, caplog):
    from puppeteer.cli.main import main
    show = tmp_path / "osc.toml"
    show.write_text('[[device]]\nurl = "osc:0?host=0.0.0.0"\nmapping = "none"\n[blink]\nauto = false\n')
    seen = _watch_live(monkeypatch)
    with caplog.at_level(logging.WARNING):
        assert main(["live", "--config", str(show), *LIVE[:2], "12", *LIVE[3:]]) == 0
    (app, _), = seen
    assert app.show.devices[0].label == "osc:0?host=0.0.0.0"
    said = [r.getMessage() for r in caplog.records if "OSC listening on every network interface at 0.0.0.0:" in r.getMessage()]
    assert said and any(s.startswith("osc:0?host=0.0.0.0: OSC listening") for s in said)   # overlay line, labelled


SHOWS = [
    ('[[device]]\nurl = "osc:9000"\n[take]\npath = "t.take"\nmod = "add"\n', "unknown key 'mod' in [take]; did you mean mode"),
    ('[[device]]\nurl = "osc:9000?hots=1"\n', "unknown option 'hots'"),
    ('[[device]]\nurl = "osc:9000"\n[window]\nfps = 0\n', "window.fps: 0 is outside"),
    ('[[device]]\nurl = "osc:9000"\n[take]\nspeed = 2\n', "[take] needs path"),
]


@pytest.mark.parametrize("text, words", SHOWS)
def test_live_and_record_read_a_show_alike(tmp_path, text, words):
    """One schema, one reader: the same file gives the same line to live and to record."""
    from puppeteer.app.show import load_show as live_show
    from puppeteer.errors import UserError
    from puppeteer.takes.show import load_show as record_show
    path = tmp_path / "show.toml"
    path.write_text(text)
    lines = []
    for load in (live_show, record_show):
        with pytest.raises(UserError) as info:
            load(path)
        lines.append(str(info.value))
    assert lines[0] == lines[1] and lines[0].startswith(f"{path}:") and words in lines[0], lines


def test_record_reads_a_show_with_a_take_and_tells_the_unmapped_device(tmp_path):
    from puppeteer.takes.show import load_show
    take = tmp_path / "t.take"
    take.write_text("")
    path = tmp_path / "show.toml"
    path.write_text(f'[[device]]\nurl = "hidreplay:{DEMO}"\n[[device]]\nurl = "osc:9000"\n'
                    '[take]\npath = "t.take"\nmode = "add"\n[window]\nfps = 30\n')
    shown = load_show(path)
    assert shown.inputs == (f"hidreplay:{DEMO}", "osc:9000") and shown.mappings == (DS4_MAPPING,)
    assert shown.fps == 30.0
    (line,) = shown.unmapped
    assert line.startswith("no mapping for 'osc:9000'") and "show.toml or run with --mapping FILE" in line


def test_play_of_a_midi_file_uses_its_controllers_default_mapping(tmp_path):
    import argparse

    import mido

    from puppeteer.cli.cmd_play import load
    from puppeteer.errors import UserError
    mid = mido.MidiFile()
    mid.tracks.append(mido.MidiTrack([mido.MetaMessage("track_name", name="nanoKONTROL2 MIDI 1"),
                                      mido.Message("control_change", control=0, value=0, time=0),
                                      mido.Message("control_change", control=0, value=127, time=240)]))
    mid.save(tmp_path / "faders.mid")
    args = argparse.Namespace(take=tmp_path / "faders.mid", mappings=[], port=None)
    take = load(args)                # fader1 up: nanokontrol2.toml's smile
    assert take.column("zygomatic_major_left").max() > 0.9 and take.column("jaw_open").max() == 0.0
    args = argparse.Namespace(take=tmp_path / "faders.mid", mappings=[], port="Some Synth")
    with pytest.raises(UserError, match="no mapping for 'midifile:.*add --mapping FILE"):
        load(args)
