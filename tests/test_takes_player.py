"""Transport (play, pause, seek, loop, speed), overdub modes, the record action and the play command."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import ControlEvent
from puppeteer.mapping.space import mapping_space
from puppeteer.takes.player import TakePlayer
from puppeteer.app.playback import TRANSPORT_KEYS
from puppeteer.takes.recorder import TakeRecorder
from puppeteer.takes.take import Take
from puppeteer.takes.transport import Transport, command, stepped
from tests.openface_support import SECONDS
from tests.takes_support import ROOT, run_cli


def ramp_take(seconds=4.0, fps=10):
    """A take in which zygomatic_major_left rises from 0 to 1 and jaw_open stays at 0.25."""
    targets = ["zygomatic_major_left", "jaw_open"]
    times = np.arange(int(seconds * fps) + 1) / fps
    values = np.c_[times / seconds, np.full(len(times), 0.25)]
    return Take({"fps": fps, "targets": targets, "rest": [0.0, 0.0]}, targets, times, values, complete=True)


def test_transport_plays_pauses_seeks_and_changes_speed():
    t = Transport(10.0)
    assert t.position(100.0) == 0.0 and t.position(102.5) == 2.5
    t.pause(103.0)
    assert t.position(200.0) == 3.0
    t.play(200.0)
    t.set_speed(2.0, 201.0)
    assert t.position(202.0) == 6.0
    t.seek(1.0, 202.0)
    assert t.position(202.5) == 2.0
    assert t.position(300.0) == 10.0 and t.finished(300.0)
    t.play(300.0)                      # play at the end starts over
    assert t.position(300.0) == 0.0


def test_transport_loops_and_reverses():
    t = Transport(4.0, loop=True)
    assert t.position(0.0) == 0.0 and t.position(5.0) == pytest.approx(1.0)
    t.set_speed(-1.0, 5.0)
    assert t.position(6.5) == pytest.approx(3.5)
    with pytest.raises(UserError, match="bad speed"):
        t.set_speed(100.0, 7.0)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(sorted(set(TRANSPORT_KEYS.values()))), st.floats(0.0, 3.0)), max_size=25))
def test_any_transport_command_sequence_keeps_the_position_in_the_take_and_replays_identically(actions):
    def run():
        t, now, seen = Transport(7.0), 0.0, []
        for action, wait in actions:
            now += wait
            name, _, arg = action.partition(":")
            command(t, name, arg, now)
            seen.append(t.position(now))
        return seen
    first = run()
    assert all(0.0 <= p <= 7.0 for p in first)
    assert first == run()


def test_transport_commands_do_what_they_say():
    t = Transport(10.0, playing=False)
    assert command(t, "goto", "end", 0.0) == "at 10.0 s" and command(t, "goto", "start", 0.0) == "at 0.0 s"
    command(t, "goto", "4", 0.0)
    command(t, "seek", "-1.5", 0.0)
    assert t.position(0.0) == 2.5
    assert command(t, "loop", "", 0.0) == "loop on" and t.loop
    assert command(t, "speed", "faster", 0.0) == "speed 2x"
    assert command(t, "speed", "reverse", 0.0) == "speed -2x"
    assert command(t, "speed", "slower", 0.0) == "speed -1x"
    assert command(t, "play", "", 0.0) == "playing"
    assert t.position(1.0) == 1.5                     # backwards at 1x
    assert stepped(8.0, True) == 8.0 and stepped(0.125, False) == 0.125
    for name, arg, words in (("speed", "fast", "unknown speed"), ("speed", "99", "bad speed"),
                             ("goto", "middle", "goto needs seconds"), ("loop", "maybe", "valid: on, off"),
                             ("rewind", "", "unknown transport command")):
        with pytest.raises(UserError, match=words):
            command(t, name, arg, 0.0)


def test_player_follows_the_transport():
    take = ramp_take()
    transport = Transport(take.duration, speed=0.5)
    player, state = TakePlayer(take, transport), FaceState(mapping_space())
    player.apply(50.0, state)
    player.apply(52.0, state)          # one second of take time at half speed
    assert state.get("zygomatic_major_left") == pytest.approx(0.25)


def test_override_mode_lets_live_input_win_until_it_rests():
    take = ramp_take()
    player = TakePlayer(take, mode="override", release=0.5)
    state = FaceState(mapping_space())
    player.apply(1.0, state)
    assert state.get("zygomatic_major_left") == pytest.approx(0.25)
    state.set("zygomatic_major_left", 0.9)         # a fader moved (the mapping engine wrote it)
    player.apply(1.1, state)
    assert state.get("zygomatic_major_left") == 0.9 and state.get("jaw_open") == 0.25
    player.apply(1.4, state)
    assert state.get("zygomatic_major_left") == 0.9
    player.apply(1.7, state)                        # still for longer than the release time
    assert state.get("zygomatic_major_left") == pytest.approx(1.7 / 4)


def test_add_mode_adds_the_take_to_live_values():
    take = ramp_take()
    player = TakePlayer(take, mode="add")
    state = FaceState(mapping_space())
    state.set("jaw_open", 0.5)
    player.apply(2.0, state)
    assert state.get("jaw_open") == pytest.approx(0.75)
    player.apply(2.5, state)                        # not added twice
    assert state.get("jaw_open") == pytest.approx(0.75)
    state.set("jaw_open", 0.1)                      # live moved
    player.apply(3.0, state)
    assert state.get("jaw_open") == pytest.approx(0.35)
    state.set("zygomatic_major_left", 0.9)
    player.apply(4.0, state)
    assert state.get("zygomatic_major_left") == 1.0   # clipped to the control's range


def test_bad_modes_and_targets_are_one_line():
    take = ramp_take()
    with pytest.raises(UserError, match="valid: take, override, add"):
        TakePlayer(take, mode="mix")
    with pytest.raises(UserError, match="take target"):
        TakePlayer(take, targets=["procerus"])
    only = TakePlayer(take, targets=["jaw_open"])
    state = FaceState(mapping_space())
    only.apply(4.0, state)
    assert state.get("zygomatic_major_left") == 0.0 and state.get("jaw_open") == 0.25


def test_the_record_action_of_a_mapping_starts_and_stops_takes(tmp_path):
    from puppeteer import resources
    from puppeteer.pipeline.frame import Frame
    from puppeteer.mapping.engine import MappingEngine
    state = FaceState(mapping_space())
    engine = MappingEngine(state)
    engine.load(resources.config_path("mappings", "nanokontrol2.toml"))
    recorder = TakeRecorder(state.space, tmp_path)
    recorder.bind(engine)
    press = lambda v, t: ControlEvent("nanoKONTROL2", "cc:1:45", v, v / 127, t)  # noqa: E731  REC button
    for i, events in enumerate([[press(127, 0.0)], [press(0, 0.05)], [], [], [press(127, 0.2)], []]):
        engine.step(events, i * 0.05)
        recorder.on_frame(Frame(i, i * 0.05, state, events))
    assert not recorder.recording and len(recorder.takes) == 1
    from puppeteer.takes.reader import load_take
    take = load_take(recorder.takes[0])
    assert take.complete and take.n_frames == 4


def test_play_offscreen_writes_the_frame_at_the_position(tmp_path, openface_csv, cli):
    # in this process; the play command through a fresh interpreter is the two tests below
    out = tmp_path / "last.png"
    done = cli("play", str(openface_csv), "--offscreen", "--frames", "3", "--size", "160x120", "--start", "7.3",
               "--screenshot", str(out))
    assert done.returncode == 0, done.stderr
    from PIL import Image
    assert Image.open(out).size == (160, 120)
    assert "played 3 frames" in done.stdout


def test_play_without_a_display_says_so_in_one_line(openface_csv):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    done = subprocess.run([sys.executable, "-m", "puppeteer", "play", str(openface_csv)], cwd=ROOT, capture_output=True,
                          text=True, env=dict(env, PYTHONPATH=str(ROOT)), timeout=60)
    assert done.returncode == 2 and "--offscreen" in done.stderr and done.stderr.count("\n") == 1


def test_play_opens_a_window_with_the_transport(xvfb_display, openface_csv):
    done = run_cli("play", str(openface_csv), "--size", "320x180", "--frames", "20", "--start", str(SECONDS + 0.9))
    assert done.returncode == 0, done.stderr
    assert "played 20 frames" in done.stdout and "space play/pause the take" in done.stdout


def test_the_live_apps_recorder_writes_takes_into_the_show_folder(tmp_path):
    from types import SimpleNamespace

    from puppeteer.pipeline.frame import Frame
    from puppeteer.face.rig import default_rig
    from puppeteer.takes.live import LiveRecorder
    from puppeteer.takes.reader import load_take
    said = []
    state = FaceState(mapping_space())
    show = SimpleNamespace(record_folder=tmp_path / "takes", fps=30, path=None)
    messages = SimpleNamespace(say=lambda line, level, key=None: said.append(line))
    recorder = LiveRecorder(state.space, default_rig(0), show, None, messages)
    path = recorder.start()
    assert recorder.recording and path.startswith(str(tmp_path / "takes"))
    for i in range(5):
        state.set("jaw_open", i / 10)
        recorder.on_frame(Frame(i, i / 30, state, []))
    line = recorder.stop()
    assert line == path and not recorder.recording
    take = load_take(path)
    assert take.complete and take.column("jaw_open").tolist() == [0.0, 0.1, 0.2, 0.3, 0.4]
    show.record_folder = "/sys/takes"
    with pytest.raises(UserError, match="cannot create the take folder"):
        LiveRecorder(state.space, default_rig(0), show, None, messages).start()
