"""Live Link Face CSV: a take the app wrote plays and exports; export then import keeps the 52
ARKit weights and the face."""

import csv
from pathlib import Path

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.face.arkit import ARKIT_SHAPES, arkit_table
from puppeteer.face.controls import FaceState
from puppeteer.mapping.space import mapping_space
from puppeteer.takes import format as fmt
from puppeteer.takes.livelink import (
    COLUMNS,
    load_livelink,
    parse_timecode,
    timecode,
    write_livelink,
)
from puppeteer.takes.load import load_any
from puppeteer.takes.take import Take

ROOT = Path(__file__).resolve().parents[1]
APP_CSV = ROOT / "tests" / "data" / "livelink" / "S07-001-head.csv"    # written by the app (NOTICE.md)
SHAPE = {n: i for i, n in enumerate(ARKIT_SHAPES)}


def app_rows():
    with APP_CSV.open(newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def weights_of(take: Take) -> np.ndarray:
    table = arkit_table(take.space)
    state = FaceState(take.space)
    return np.array([table.weights(take.state(i, state)) for i in range(take.n_frames)])


def synthetic_take(targets: list[str], frames: int = 24, fps: float = 30.0, seed: int = 3) -> Take:
    space = mapping_space()
    rng = np.random.default_rng(seed)
    values = np.column_stack([
        np.clip(0.5 + 0.45 * np.sin(np.arange(frames) / 4 + rng.uniform(0, 6)), space.control(t).low,
                space.control(t).high) if ":" not in t else rng.uniform(0, 1, frames) for t in targets])
    header = fmt.header(space, fps, now=1_700_000_000.25)
    header["targets"], header["rest"] = targets, fmt.rest_of(space, targets)
    return Take(header, targets, np.arange(frames) / fps, values, complete=True)


def test_the_apps_file_is_recognised_beside_openface():
    take = load_any(APP_CSV)
    assert take.header["source"]["kind"] == "livelink"
    assert take.n_frames == 10
    assert take.fps == pytest.approx(30.0, abs=0.05)          # every second frame of 60 fps timecode
    assert take.header["source"]["timecode_rate"] == 60


def test_the_apps_shapes_become_the_controls_that_show_them():
    names, rows = app_rows()
    take = load_livelink(APP_CSV)
    col = {n: i for i, n in enumerate(names)}
    last = rows[-1]
    assert take.column("orbicularis_oculi_palpebralis_left")[-1] == pytest.approx(float(last[col["EyeBlinkLeft"]]))
    assert take.column("jaw_open")[-1] == pytest.approx(float(last[col["JawOpen"]]))
    first = rows[0]      # eyes up: gaze_y is the mean of the two eyeLookUp weights
    up = (float(first[col["EyeLookUpLeft"]]) + float(first[col["EyeLookUpRight"]])) / 2
    assert take.column("gaze_y")[0] == pytest.approx(up)
    # the app's eye angles agree with the shapes: looking up is negative pitch there
    assert float(first[col["LeftEyePitch"]]) < 0 < take.column("gaze_y")[0]


def test_the_apps_file_plays_and_exports(tmp_path, capsys):
    from puppeteer.cli.main import main
    out = tmp_path / "again.csv"
    assert main(["export", str(APP_CSV), "--livelink", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    with out.open(newline="") as fh:
        rows = list(csv.reader(fh))
    assert tuple(rows[0]) == COLUMNS and len(rows) == 11
    _, original = app_rows()
    assert [r[0] for r in rows[1:]] == [r[0] for r in original]      # the take's own timecodes
    assert all(r[1] == "61" for r in rows[1:])
    again = load_livelink(out)
    first = load_livelink(APP_CSV)
    assert np.abs(weights_of(again) - weights_of(first)).max() < 1e-6
    shot = tmp_path / "last.png"
    assert main(["play", str(APP_CSV), "--offscreen", "--size", "160x120", "--samples", "0",
                 "--frames", "3", "--screenshot", str(shot)]) == 0
    assert "played 3 frames" in capsys.readouterr().out and shot.stat().st_size > 0


def test_export_then_import_keeps_the_52_weights_and_the_face(tmp_path):
    from puppeteer.face.rig import default_rig
    space = mapping_space()
    table = arkit_table(space)
    # every control import writes: the face comes back exactly, the inner brows moving together
    # (ARKit has one browInnerUp for both; an asymmetric inner brow comes back as its mean)
    take = synthetic_take(table.imported_controls() + ["head_yaw", "head_pitch", "head_roll"])
    take.values[:, take.targets.index("frontalis_inner_left")] = take.column("frontalis_inner_right")
    path = tmp_path / "take.csv"
    assert write_livelink(take, path) == take.n_frames
    back = load_any(path)
    assert np.abs(weights_of(back) - weights_of(take)).max() < 1e-3
    for name in ("head_yaw", "head_pitch", "head_roll"):
        assert np.abs(back.column(name) - take.column(name)).max() < 1e-6
    rig = default_rig(0)
    worst = 0.0
    state_a, state_b = FaceState(take.space), FaceState(back.space)
    for i in range(0, take.n_frames, 6):
        a = rig.solve(take.state(i, state_a))
        b = rig.solve(back.state(i, state_b))
        worst = max(worst, float(np.abs(a - b).max()))
    assert worst < 1e-4, worst          # cm


def test_blends_come_back_as_one_spelling_with_the_same_weights(tmp_path):
    take = synthetic_take(["blink", "procerus", "au:AU12", "zygomatic_minor_left"])
    path = tmp_path / "take.csv"
    write_livelink(take, path)
    back = load_livelink(path)
    assert np.abs(weights_of(back) - weights_of(take)).max() < 1e-3
    assert "blink" not in back.targets         # both lids closing, written as the two lids
    assert np.abs(back.column("orbicularis_oculi_palpebralis_left") - take.column("blink")).max() < 1e-6


def test_timecodes():
    assert parse_timecode("12:27:47:47.169") == (12 * 3600 + 27 * 60 + 47, pytest.approx(47.169))
    assert timecode(12 * 3600 + 27 * 60 + 47 + 47.169 / 60) == "12:27:47:47.169"
    assert timecode(59.9999999) == "00:01:00:00.000"
    with pytest.raises(ValueError):
        parse_timecode("12:27:47")


@pytest.mark.parametrize("text, words", [
    ("Timecode,BlendShapeCount,EyeBlinkLeft\n", "no frames"),
    ("Timecode,BlendShapeCount,EyeBlinkLeft\nnoon,61,0.5\n", "timecode 'noon'"),
    ("Timecode,BlendShapeCount,EyeBlinkLeft\n00:00:00:130.0,61,0.5\n", "no timecode rate"),
])
def test_unusable_files_are_one_line_errors(tmp_path, text, words):
    path = tmp_path / "clip.csv"
    path.write_text(text)
    with pytest.raises(UserError, match=words):
        load_any(path)


def test_a_partial_file_reads_what_it_has(tmp_path):
    path = tmp_path / "clip.csv"
    path.write_text("timecode,BlendshapeCount,JawOpen,EyeBlinkRight\n"
                    "01:00:00:00.000,61,0.5,0.25\n01:00:00:02.000,61,0.75,junk\n01:00:00:04.000,61\n")
    take = load_any(path)
    assert take.n_frames == 2 and take.fps == pytest.approx(30.0)
    assert list(take.column("jaw_open")) == [0.5, 0.75]
    assert list(take.column("orbicularis_oculi_palpebralis_right")) == [0.25, 0.0]
    assert any("no column for EyeBlinkLeft" in p for p in take.problems)
    assert any("1 rows" in p for p in take.problems)


def test_a_failed_write_leaves_no_file(tmp_path, monkeypatch):
    take = synthetic_take(["jaw_open"], frames=3)
    with pytest.raises(UserError, match="no folder"):
        write_livelink(take, tmp_path / "missing" / "x.csv")
    from puppeteer.takes import livelink

    def broken(*args, **kwargs):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(livelink.os, "replace", broken)
    with pytest.raises(UserError, match="No space left"):
        write_livelink(take, tmp_path / "x.csv")
    assert list(tmp_path.iterdir()) == []


def test_a_shows_take_can_be_a_live_link_face_csv(tmp_path):
    import shutil

    from puppeteer.app.show import load_show
    from puppeteer.takes.overdub import show_take
    shutil.copy(APP_CSV, tmp_path / "capture.csv")
    (tmp_path / "show.toml").write_text('title = "t"\n[take]\npath = "capture.csv"\nmode = "take"\nloop = false\n')
    player, _transport = show_take(load_show(tmp_path / "show.toml").take)
    state = FaceState(mapping_space())
    player.apply(0.0, state)
    assert state.get("gaze_y") == pytest.approx(load_livelink(APP_CSV).column("gaze_y")[0])
