"""Takes, OpenFace clips and MIDI files are not trusted for their length, times or nesting."""

import json
import math
import struct

import mido
import pytest
from hypothesis import given, settings, strategies as st

from puppeteer.errors import UserError
from puppeteer.takes import format as fmt
from puppeteer.inputs.midi.file import TempoMap, tracks
from puppeteer.takes.openface import load_openface
from puppeteer.takes.reader import parse_take

HEADER = {"type": "header", "format": fmt.FORMAT, "version": fmt.VERSION, "fps": 30.0, "targets": ["jaw_open"]}


def take_bytes(*records, header=None) -> bytes:
    lines = [json.dumps(header or HEADER)] + [r if isinstance(r, str) else json.dumps(r) for r in records]
    return ("\n".join(lines) + "\n").encode()


def frame(i, t, v=0.5):
    return {"type": "frame", "i": i, "t": t, "v": [v]}


@pytest.mark.parametrize("bad", ['{"type":"frame","i":1,"t":NaN,"v":[0.5]}',
                                 '{"type":"frame","i":1,"t":Infinity,"v":[0.5]}',
                                 '{"type":"frame","i":1,"t":1e9,"v":[0.5]}',
                                 '{"type":"frame","i":1,"t":0.1,"v":[NaN]}',
                                 '{"type":"event","i":1,"t":1e9,"device":"d","control":"c","raw":1,"value":0.5}',
                                 "[" * 200_000])
def test_a_hostile_record_is_skipped_and_named(bad):
    take = parse_take(take_bytes(frame(0, 0.0), bad, frame(2, 0.2)))
    assert take.n_frames == 2 and take.duration == pytest.approx(0.2) and not take.events
    assert any("line 3: damaged record skipped" in p for p in take.problems)


@pytest.mark.parametrize("fps", ["fast", 0, -1, 1e9, None, True])
def test_a_header_frame_rate_that_is_not_one_is_refused(fps):
    with pytest.raises(UserError, match="is not a frame rate in 1..1000"):
        parse_take(take_bytes(frame(0, 0.0), header=dict(HEADER, fps=fps)))


def test_a_header_nested_too_deep_is_not_a_take():
    with pytest.raises(UserError, match="not a puppeteer take"):
        parse_take(b"[" * 200_000 + b"\n")


def test_frames_spanning_more_than_a_day_are_refused():
    with pytest.raises(UserError, match="more than a take may"):
        parse_take(take_bytes(frame(0, -80_000.0), frame(1, 80_000.0)))


# -- OpenFace ---------------------------------------------------------------------------------------------
OF_HEAD = "frame, timestamp, confidence, success, AU12_r, AU12_c\n"


def clip(tmp_path, rows):
    path = tmp_path / "clip.csv"
    path.write_text(OF_HEAD + "".join(rows))
    return path


def test_openface_without_a_readable_timestamp_is_one_line(tmp_path):
    with pytest.raises(UserError, match="no row has a readable timestamp"):
        load_openface(clip(tmp_path, ["1, x, 0.9, 1, 2.0, 1\n", "2, , 0.9, 1, 2.0, 1\n"]))


def test_openface_timestamps_over_a_day_are_refused(tmp_path):
    with pytest.raises(UserError, match="more than a clip"):
        load_openface(clip(tmp_path, ["1, 0, 0.9, 1, 2.0, 1\n", "2, 1e9, 0.9, 1, 2.0, 1\n"]))


def test_low_confidence_rows_hold_the_last_good_row_and_are_counted(tmp_path):
    path = clip(tmp_path, ["1, 0.0, 0.95, 1, 5.0, 1\n", "2, 0.1, 0.05, 1, 0.0, 1\n",
                           "3, 0.2, 0.90, 1, , 1\n", "4, 0.3, 0.90, 1, 2.5, 1\n"])
    take = load_openface(path)
    au = take.values[:, take.targets.index(next(t for t in take.targets if "12" in t))]
    assert au.tolist() == [1.0, 1.0, 1.0, 0.5]        # rows 2 (confidence 0.05) and 3 (empty) held
    assert "1 frames with confidence below 0.5 (--min-confidence): held over" in take.problems
    assert "1 frames with an empty or unreadable cell: held over" in take.problems
    loose = load_openface(path, min_confidence=0.0)
    assert loose.values[1, 0] == 0.0
    with pytest.raises(UserError, match="min-confidence"):
        load_openface(path, min_confidence=2.0)


# -- MIDI files ------------------------------------------------------------------------------------------
def smf(division: int, *track_bodies: bytes) -> bytes:
    out = b"MThd" + struct.pack(">IHHH", 6, 1, len(track_bodies), division)
    for body in track_bodies:
        out += b"MTrk" + struct.pack(">I", len(body)) + body
    return out


END = b"\x00\xff\x2f\x00"


def test_midi_division_zero_is_refused(tmp_path):
    path = tmp_path / "z.mid"
    path.write_bytes(smf(0, b"\x00\xb0\x07\x40" + END))
    with pytest.raises(UserError, match="MIDI division 0"):
        tracks(path)


def test_the_largest_delta_time_is_refused_not_played_for_years(tmp_path):
    path = tmp_path / "far.mid"
    path.write_bytes(smf(96, b"\xff\xff\xff\x7f\xb0\x07\x40" + END))
    assert len(path.read_bytes()) < 40
    with pytest.raises(UserError, match="later than a take may last"):
        tracks(path)


def test_too_many_tracks_are_refused(tmp_path):
    path = tmp_path / "many.mid"
    path.write_bytes(smf(96, *[END] * 1100))
    with pytest.raises(UserError, match="1100 tracks, more than 1024"):
        tracks(path)


def test_same_name_tracks_get_numbered_names(tmp_path):
    mid = mido.MidiFile(type=1)
    for _ in range(30):
        mid.tracks.append(mido.MidiTrack([mido.MetaMessage("track_name", name="pad"),
                                          mido.Message("control_change", control=1, value=2)]))
    mid.save(tmp_path / "same.mid")
    names = [name for name, _, _ in tracks(tmp_path / "same.mid")]
    assert names[:3] == ["pad", "pad (2)", "pad (3)"] and len(set(names)) == 30


def walk(tick, tempos, tpb):
    """The tempo walk as the file format defines it, change by change (the reference)."""
    t, last, tempo = 0.0, 0, 500000
    for at, new in tempos:
        if at >= tick:
            break
        t += (at - last) * tempo / tpb / 1e6
        last, tempo = at, new
    return t + (tick - last) * tempo / tpb / 1e6


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 5000), st.integers(1, 2_000_000)), max_size=30),
       st.lists(st.integers(0, 6000), min_size=1, max_size=20), st.integers(1, 32767))
def test_tempo_map_by_bisection_agrees_with_the_walk(changes, ticks, tpb):
    changes = sorted(changes)
    seconds = TempoMap(changes, tpb)
    for tick in ticks:
        assert math.isclose(seconds(tick), walk(tick, changes, tpb), rel_tol=1e-9, abs_tol=1e-9)


def test_events_too_long_for_a_remapped_take_are_refused_before_allocating(tmp_path):
    from puppeteer.inputs.events import ControlEvent
    from puppeteer.takes.remap import MAX_FRAMES, take_from_events
    mapping = tmp_path / "m.toml"
    mapping.write_text('[[map]]\ncontrol = "cc:1:0"\ntarget = "jaw_open"\n')
    far = ControlEvent("d", "cc:1:0", 1, 0.5, MAX_FRAMES / 60.0 + 10.0, "cc")
    with pytest.raises(UserError, match="more than 1,000,000"):
        take_from_events([far], [mapping], 60.0)


def test_sixteen_thousand_tempo_changes_read_in_one_pass(tmp_path):
    # the walk per message was quadratic (39 s for 16k changes); by bisection it is one pass
    mid = mido.MidiFile(type=1, ticks_per_beat=96)
    conductor = mido.MidiTrack([mido.MetaMessage("set_tempo", tempo=400000 + (k % 7) * 1000, time=1)
                                for k in range(16000)])
    notes = mido.MidiTrack([mido.MetaMessage("track_name", name="pad")] +
                           [mido.Message("control_change", control=1, value=k % 128, time=8) for k in range(2000)])
    mid.tracks += [conductor, notes]
    mid.save(tmp_path / "tempo.mid")
    ((name, msgs, _),) = tracks(tmp_path / "tempo.mid")
    expected = walk(16000, sorted((k + 1, 400000 + (k % 7) * 1000) for k in range(16000)), 96)
    assert name == "pad" and len(msgs) == 2000
    assert msgs[-1][0] == pytest.approx(expected, rel=1e-9)
