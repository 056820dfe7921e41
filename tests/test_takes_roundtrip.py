"""Record -> load -> play gives back the very face states; the file is what docs/takes.md says."""

from __future__ import annotations

import json

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.mapping.space import mapping_space
from puppeteer.takes import format as fmt
from puppeteer.takes.player import TakePlayer
from puppeteer.takes.reader import load_take, parse_take
from puppeteer.takes.recorder import TakeRecorder
from tests.takes_support import performance, same_state


def record(path, space, frames=240, seed=0, **kw):
    recorder = TakeRecorder(space, path, fps=60, rig_id=fmt.rig_identity(default_rig(0)), **kw)
    assert recorder.start(), recorder.message
    expected, events = [], []
    for frame, state in performance(space, frames, seed):
        recorder.on_frame(frame)
        expected.append(state)
        events.append(list(frame.events))
    assert recorder.stop() == path
    return expected, events


def test_record_load_play_gives_the_same_states(tmp_path):
    space = mapping_space()
    expected, _ = record(tmp_path / "a.jsonl", space)
    take = load_take(tmp_path / "a.jsonl")
    assert take.complete and not take.problems
    assert take.n_frames == len(expected)
    player = TakePlayer(take)
    out = FaceState(take.space)
    for i, want in enumerate(expected):
        player.apply(float(take.times[i]), out)
        assert same_state(out, want), f"frame {i} differs"
        assert same_state(take.state(i), want)


def test_events_come_back_with_their_frames(tmp_path):
    space = mapping_space()
    _, events = record(tmp_path / "a.jsonl", space, frames=50)
    take = load_take(tmp_path / "a.jsonl")
    flat = [(i, ev) for i, evs in enumerate(events) for ev in evs]
    assert len(take.events) == len(flat)
    for got, (i, ev) in zip(take.events, flat):
        assert got.frame == i
        assert (got.event.device, got.event.control, got.event.raw, got.event.value, got.event.kind) == \
            (ev.device, ev.control, ev.raw, ev.value, ev.kind)


def test_header_holds_what_the_spec_promises(tmp_path):
    space = mapping_space()
    from puppeteer.mapping.engine import MappingEngine
    from puppeteer import resources
    engine = MappingEngine(FaceState(space))
    mapping = engine.load(resources.config_path("mappings", "nanokontrol2.toml"))
    record(tmp_path / "a.jsonl", space, frames=5, mapping=mapping)
    head = json.loads((tmp_path / "a.jsonl").read_text().splitlines()[0])
    assert head["format"] == fmt.FORMAT and head["version"] == fmt.VERSION
    assert head["rig"] == fmt.rig_identity(default_rig(0))
    assert head["targets"] == space.targets() and len(head["rest"]) == len(head["targets"])
    assert head["fps"] == 60 and head["start_unix"] > 1.6e9 and head["created"].startswith("20")
    text = resources.config_path("mappings", "nanokontrol2.toml").read_text()
    assert head["mapping"]["files"][0]["text"] == text


def test_every_line_is_one_json_record_in_order(tmp_path):
    space = mapping_space()
    record(tmp_path / "a.jsonl", space, frames=130)
    lines = (tmp_path / "a.jsonl").read_text().splitlines()
    kinds = [json.loads(line)["type"] for line in lines]
    assert kinds[0] == "header" and kinds[-1] == "end"
    assert kinds.count("frame") == 130 and "mark" in kinds
    frames = [json.loads(line)["i"] for line in lines if '"type":"frame"' in line]
    assert frames == list(range(130))


def test_rig_identity_tells_rigs_apart():
    rig = default_rig(0)
    assert fmt.rig_identity(rig) == fmt.rig_identity(rig)
    assert fmt.rig_identity(default_rig(1)) != fmt.rig_identity(rig)


def test_takes_with_names_the_configs_lack_still_load(tmp_path):
    space = mapping_space()
    record(tmp_path / "a.jsonl", space, frames=3)
    lines = (tmp_path / "a.jsonl").read_text().splitlines()
    head = json.loads(lines[0])
    head["targets"] += ["au:AU99", "retired_muscle"]
    head["rest"] += [0.0, 0.0]
    body = []
    for line in lines[1:]:
        rec = json.loads(line)
        if rec["type"] == "frame":
            rec["v"] += [0.75, 0.5]
        body.append(json.dumps(rec))
    take = parse_take(("\n".join([json.dumps(head)] + body) + "\n").encode())
    assert "retired_muscle" in take.unplayable
    if "au:AU99" in take.unplayable:          # the configs define their AUs: AU99 is not one
        assert take.space.action_units == mapping_space().action_units
    else:
        assert take.state(1).get("au:AU99") == 0.75


def test_a_take_extends_only_vocabularies_the_configs_leave_empty():
    from puppeteer.face.controls import ControlSpace
    from puppeteer.takes.take import space_for
    base = mapping_space()
    bare = ControlSpace(base.controls, ("happiness",), ())
    space, unknown = space_for(["au:AU12", "expression:joy", "jaw_open", "gone"], bare)
    assert space.action_units == ("AU12",) and space.expressions == ("happiness",)
    assert unknown == ["expression:joy", "gone"]


@pytest.mark.parametrize("data, words", [
    (b"", "empty"),
    (b"hello\n", "not a puppeteer take"),
    (b'{"type":"header","format":"puppeteer-take","version":99,"targets":[]}\n', "version 99"),
    (b"\x00\xff\xfe garbage\n", "not a puppeteer take"),
])
def test_files_that_are_not_takes_are_one_line_errors(data, words):
    with pytest.raises(UserError, match=words) as err:
        parse_take(data, "x.jsonl")
    assert "\n" not in str(err.value)


def test_playing_an_empty_take_is_refused(tmp_path):
    space = mapping_space()
    record(tmp_path / "a.jsonl", space, frames=0)
    with pytest.raises(UserError, match="no frames"):
        TakePlayer(load_take(tmp_path / "a.jsonl"))


def test_sampling_between_frames_interpolates_or_holds(tmp_path):
    space = mapping_space()
    record(tmp_path / "a.jsonl", space, frames=20)
    take = load_take(tmp_path / "a.jsonl")
    t0, t1 = take.times[4], take.times[5]
    mid = TakePlayer(take).sample((t0 + t1) / 2)
    assert np.allclose(mid, (take.values[4] + take.values[5]) / 2)
    assert np.array_equal(TakePlayer(take, interpolate="hold").sample((t0 + t1) / 2), take.values[4])
    assert np.array_equal(TakePlayer(take).sample(-5.0), take.values[0])
    assert np.array_equal(TakePlayer(take).sample(1e6), take.values[-1])
