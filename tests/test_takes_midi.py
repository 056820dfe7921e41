"""MIDI files: a take's events round-trip through a .mid, and a .mid plays through a mapping live."""

from __future__ import annotations

import mido
import numpy as np
import pytest

from puppeteer import resources
from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import ControlEvent, EventQueue
from puppeteer.inputs.midi.simsource import SimulatedMidiSource
from puppeteer.inputs.midi.simulate import random_walk
from puppeteer.inputs import profiles
from puppeteer.inputs.open import open_source
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.space import mapping_space
from puppeteer.takes.capture import Capture
from puppeteer.inputs.midi.file import TEMPO, TICKS_PER_BEAT, read_midi
from puppeteer.takes.midifile import seconds_to_ticks, write_midi
from puppeteer.takes.reader import load_take
from puppeteer.takes.recorder import TakeRecorder
from puppeteer.takes.remap import remap, take_from_events
from puppeteer.takes.take import Take, TakeEvent

TICK = TEMPO / 1e6 / TICKS_PER_BEAT
MAPPING = resources.config_path("mappings", "nanokontrol2.toml")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A take recorded from a simulated nanoKONTROL2 through the real adapter and mapping."""
    from puppeteer.inputs.midi import simbackend
    simbackend.reset()
    path = tmp_path_factory.mktemp("midi") / "take.jsonl"
    space = mapping_space()
    engine = MappingEngine(FaceState(space))
    mapping = engine.load(MAPPING)
    queue = EventQueue()
    profile = profiles.get("nanokontrol2")
    source = SimulatedMidiSource(queue, profile, random_walk(profile, rate=120, seed=3), feedback=False)
    engine.attach(source)
    recorder = TakeRecorder(space, path, 60, mapping=mapping)
    recorder.start()
    with source:
        assert source.wait_until(lambda: source.status == "connected", 5)
        Capture(engine, queue, [recorder], 60, duration=1.2).run()
    recorder.stop()
    simbackend.reset()
    return load_take(path)


def key(ev: ControlEvent):
    return ev.device, ev.control, ev.raw, ev.value, ev.kind, ev.relative, ev.velocity


def test_midi_events_round_trip_through_a_file(tmp_path, recorded):
    assert len(recorded.events) > 50
    assert write_midi(recorded, tmp_path / "t.mid") == 1
    back = read_midi(tmp_path / "t.mid")
    assert [key(e) for e in back] == [key(e.event) for e in recorded.events]
    assert max(abs(b.timestamp - max(0.0, e.time)) for b, e in zip(back, recorded.events)) <= TICK


def test_the_file_is_cc_automation_a_daw_can_edit(tmp_path, recorded):
    write_midi(recorded, tmp_path / "t.mid")
    mid = mido.MidiFile(tmp_path / "t.mid")
    names = [m.name for t in mid.tracks for m in t if m.type == "track_name"]
    assert recorded.events[0].event.device in names
    ccs = {(m.channel, m.control) for t in mid.tracks for m in t if m.type == "control_change"}
    controls = {e.event.control for e in recorded.events if e.event.kind == "cc"}
    assert {f"cc:{ch + 1}:{n}" for ch, n in ccs} == controls   # one CC lane per control


def test_every_kind_of_midi_event_and_other_devices_round_trip(tmp_path):
    evs = [ControlEvent("pads", "note:10:36", 100, 100 / 127, 0.10, "note", velocity=100 / 127),
           ControlEvent("pads", "note:10:36", 0, 0.0, 0.20, "note"),
           ControlEvent("pads", "pitchbend:2", 12000, 12000 / 16383, 0.25, "pitchbend"),
           ControlEvent("pads", "aftertouch:1", 64, 64 / 127, 0.30, "aftertouch"),
           ControlEvent("pads", "program:1", 5, 5 / 127, 0.35, "program"),
           ControlEvent("pads", "nrpn:1:300", 9000, 9000 / 16383, 0.40, "nrpn"),
           ControlEvent("pads", "cc:1:7", 33, 33 / 127, 0.45, "cc"),
           ControlEvent("DualShock 4", "left_stick_x", 0.5, 0.5, 0.5, "axis"),
           ControlEvent("DualShock 4", "cross", 1.0, 1.0, 0.55, "button", velocity=1.0),
           ControlEvent("DualShock 4", "wheel", 3.0, 3.0, 0.6, "axis", relative=True)]
    take = Take({"fps": 60, "targets": []}, [], np.zeros(1), np.zeros((1, 0)),
                [TakeEvent(0, e.timestamp, e) for e in evs])
    assert write_midi(take, tmp_path / "k.mid") == 2
    back = {(e.device, e.control): e for e in read_midi(tmp_path / "k.mid")}
    for e in evs[:7]:
        assert key(back[(e.device, e.control)]) == key(e) or e.control == "note:10:36"
    assert back[("DualShock 4", "left_stick_x")].value == pytest.approx(0.5, abs=1 / 127)
    assert back[("DualShock 4", "cross")].kind == "button" and back[("DualShock 4", "cross")].value == 1.0
    wheel = back[("DualShock 4", "wheel")]
    assert wheel.relative and wheel.value == 3.0


def test_a_mid_through_the_mapping_engine_gives_the_face_of_the_original_events(tmp_path, recorded):
    write_midi(recorded, tmp_path / "t.mid")
    from_file = take_from_events(read_midi(tmp_path / "t.mid"), [MAPPING], fps=60)
    # the file keeps event times to a tick: the same events at those times, remapped directly,
    # must give the very same face (smoothing and envelopes see the same times)
    snapped = [TakeEvent(e.frame, seconds_to_ticks(e.time) * TICK, e.event) for e in recorded.events]
    direct = remap(Take(recorded.header, recorded.targets, recorded.times, recorded.values, snapped), [MAPPING], fps=60)
    n = min(from_file.n_frames, direct.n_frames)
    assert n >= recorded.n_frames - 2
    assert np.abs(from_file.values[:n] - direct.values[:n]).max() < 1e-9
    moved = np.ptp(direct.values, axis=0) > 0
    assert moved.sum() >= 3                                               # the performance moves the face


def test_an_event_on_a_frames_time_is_that_frames_whatever_the_rounding():
    # A tick on a frame boundary comes out of a MIDI file's tempo map a bit or two away from the
    # same tick snapped directly (ticks * TEMPO / tpb / 1e6 against ticks * TICK): both must fall
    # in the same frame, or the two faces differ by a frame of smoothing.
    ticks = 7 * TICKS_PER_BEAT * 1e6 / TEMPO / 60      # 7 frames at 60 fps
    a = ticks * TEMPO / TICKS_PER_BEAT / 1e6
    frames = []
    for t in (a, 7 / 60, np.nextafter(7 / 60, 1.0)):
        ev = ControlEvent("nanoKONTROL2", "cc:1:0", 127, 1.0, t, "absolute", False, None)
        frames.append(take_from_events([ev], [MAPPING], fps=60).events[0].frame)
    assert frames == [7, 7, 7]


def test_a_mid_plays_down_the_simulated_wire_into_the_real_adapter(tmp_path, recorded, sim):
    write_midi(recorded, tmp_path / "t.mid")
    queue = EventQueue()
    source = open_source(f"midifile:{tmp_path / 't.mid'}?speed=8", queue)
    engine = MappingEngine(FaceState(mapping_space()))
    engine.load(MAPPING)
    with source:
        assert source.done.wait(10)
        assert source.wait_until(lambda: source.events >= len(recorded.events), 5)
    live = queue.drain()
    assert [key(e) for e in live] == [key(e.event) for e in recorded.events]
    for ev in live:                      # the mapping turns them into a moving face
        engine.step([ev], ev.timestamp)
    for k in range(1, 60):
        engine.step([], live[-1].timestamp + k / 60)
    moved = [c.name for c in engine.state.space.controls
             if engine.state.get(c.name) != c.rest]
    assert len(moved) >= 3


@pytest.mark.parametrize("url, words", [
    ("midifile:nope.mid", "no MIDI file"),
    ("midifile:{mid}?speed=0", "bad value '0' for option 'speed'"),
    ("midifile:{mid}?colour=red", "unknown option 'colour'"),
])
def test_bad_midifile_urls_are_one_line(tmp_path, recorded, url, words):
    write_midi(recorded, tmp_path / "t.mid")
    with pytest.raises(UserError, match=words):
        open_source(url.format(mid=tmp_path / "t.mid"), EventQueue())


def test_not_a_midi_file_and_a_take_without_events_are_one_line(tmp_path):
    (tmp_path / "x.mid").write_bytes(b"hello, not MIDI")
    with pytest.raises(UserError, match="not a Standard MIDI File"):
        read_midi(tmp_path / "x.mid")
    take = Take({"fps": 60, "targets": [], "source": {"kind": "openface"}}, [], np.zeros(1), np.zeros((1, 0)))
    with pytest.raises(UserError, match="openface has no control events"):
        write_midi(take, tmp_path / "y.mid")
