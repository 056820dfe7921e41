"""OpenFace 2 CSV import: the shared 30 s clip's smiles and blinks land in the face state on time."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from scipy.signal import find_peaks

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.takes.openface import load_openface
from puppeteer.takes.player import TakePlayer
from tests.takes_support import OPENFACE


def csv_columns(path=OPENFACE):
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {k.strip(): np.array([float(r[k]) for r in rows]) for k in rows[0]}


@pytest.fixture(scope="module")
def clip():
    return csv_columns()


@pytest.fixture(scope="module")
def take():
    return load_openface(OPENFACE)


def face_trace(take, target, times):
    """The face state's level of ``target`` at each of ``times``, through the player."""
    player, state = TakePlayer(take), FaceState(take.space)
    out = []
    for t in times:
        player.apply(float(t), state)
        out.append(state.get(target))
    return np.array(out)


def test_every_frame_of_the_clip_is_imported(take, clip):
    assert take.n_frames == len(clip["timestamp"])
    assert np.allclose(take.times, clip["timestamp"] - clip["timestamp"][0])
    assert take.header["source"]["kind"] == "openface"
    assert abs(take.fps - (len(clip["timestamp"]) - 1) / clip["timestamp"][-1]) < 1e-3


@pytest.mark.parametrize("au", ["AU45", "AU12"])
def test_peaks_appear_in_the_face_state_at_the_same_times(take, clip, au):
    """Peaks found in the CSV are peaks of the face state, at the same time, at the same height."""
    raw = clip[f"{au}_r"]
    ts = clip["timestamp"] - clip["timestamp"][0]
    grid = np.arange(0.0, ts[-1], 1.0 / 120.0)          # sample the face twice as densely as the clip
    face = face_trace(take, f"au:{au}", grid)
    scale = take.header["source"]["au_scale"]
    if au == "AU12":   # the clip's one smile is at its very start: compare where the maxima are
        assert abs(grid[np.argmax(face)] - ts[np.argmax(raw)]) <= 1.0 / 58
        assert face.max() == pytest.approx(raw.max() / scale)
        return
    peaks, _ = find_peaks(raw, prominence=0.2)
    assert len(peaks) >= 4                              # the clip blinks several times
    face_peaks, _ = find_peaks(face, prominence=0.2 / scale)
    assert len(face_peaks) == len(peaks)
    for csv_peak, face_peak in zip(peaks, face_peaks):
        assert abs(grid[face_peak] - ts[csv_peak]) <= 1.0 / 58   # within one frame of the clip
    at_frames = face_trace(take, f"au:{au}", ts[peaks])            # and at the clip's own times,
    assert np.allclose(at_frames, raw[peaks] / scale)               # exactly the clip's values


def test_the_clip_is_on_the_0_to_1_scale_already_and_auto_sees_it(take, clip):
    assert take.header["source"]["au_scale"] == 1.0
    assert "already divided by 5" in take.header["source"]["au_scale_reason"]
    forced = load_openface(OPENFACE, au_scale="5")
    assert np.allclose(forced.column("au:AU45"), clip["AU45_r"] / 5)


def test_gaze_and_head_pose_become_controls(take, clip):
    for name in ("gaze_x", "gaze_y", "head_yaw", "head_pitch", "head_roll"):
        column = take.column(name)
        assert column.min() >= -1 and column.max() <= 1 and np.ptp(column) > 0.05, name
    # centred head pose: the median pose of the clip faces the viewer
    assert abs(np.median(take.column("head_yaw"))) < 1e-9
    # turning the head right (OpenFace pose_Ry up) turns head_yaw towards the subject's right (down)
    assert np.corrcoef(take.column("head_yaw"), clip["pose_Ry"])[0, 1] < -0.99
    assert np.corrcoef(take.column("gaze_y"), clip["gaze_angle_y"] - clip["pose_Rx"])[0, 1] < -0.99


def full_output(tmp_path, failed: slice):
    """The shared clip rewritten as raw OpenFace output: leading spaces, face_id, landmarks, AUxx_c,
    0..5 intensities, and a stretch of lost frames (success 0, garbage values)."""
    with open(OPENFACE, newline="") as fh:
        rows = list(csv.reader(fh))
    head, body = rows[0], rows[1:]
    au = [i for i, n in enumerate(head) if n.endswith("_r")]
    names = head[:1] + ["face_id"] + head[1:] + ["x_0", "y_0"] + [head[i][:-2] + "_c" for i in au]
    out = []
    for n, row in enumerate(body):
        row = list(row)
        for i in au:
            row[i] = f"{float(row[i]) * 5:.2f}"
        lost = failed.start <= n < failed.stop
        if lost:
            row[head.index("success")] = "0"
            for i in au:
                row[i] = "-1"
        out.append(row[:1] + ["0"] + row[1:] + ["512.3", "300.1"] + [("1" if float(row[i]) > 0.5 else "0") for i in au])
        other = [("0" if i in au else v) for i, v in enumerate(row)]
        out.append(other[:1] + ["1"] + other[1:] + ["0", "0"] + ["0"] * len(au))   # a second, still face
    path = tmp_path / "full.csv"
    path.write_text("\n".join(", ".join(r) for r in [names] + out) + "\n")
    return path


def test_full_openface_output_is_read_and_lost_frames_are_held(tmp_path, clip):
    path = full_output(tmp_path, slice(400, 430))
    take = load_openface(path)
    assert take.header["source"]["au_scale"] == 5.0 and take.n_frames == len(clip["timestamp"])
    au45 = take.column("au:AU45")
    assert np.allclose(au45[:400], np.round(clip["AU45_r"][:400] * 5, 2) / 5)
    assert np.all(au45[400:430] == au45[399])           # held over from the last tracked frame
    assert au45[430] == pytest.approx(round(clip["AU45_r"][430] * 5, 2) / 5)
    assert any("held over" in p for p in take.problems)
    other = load_openface(path, face=1)
    assert other.column("au:AU45").max() == 0.0


@pytest.mark.parametrize("text, words", [
    ("", "empty"),
    ("a,b,c\n1,2,3\n", "not OpenFace output"),
    ("frame, timestamp, success, AU12_r\n", "no frames"),
])
def test_unusable_files_are_one_line_errors(tmp_path, text, words):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(UserError, match=words) as err:
        load_openface(path)
    assert "\n" not in str(err.value)


def test_bad_options_are_one_line_errors():
    with pytest.raises(UserError, match="valid: auto, 1, 5"):
        load_openface(OPENFACE, au_scale="3")
    with pytest.raises(UserError, match="valid: centre, camera"):
        load_openface(OPENFACE, head="up")
