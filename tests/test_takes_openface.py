"""OpenFace 2 CSV import: smiles and blinks at known times land in the face state on time.

The clip is one the tests write in OpenFace 2's real column layout (tests/openface_support.py);
the tests about the real 30 s recording read it from ../shared and skip without it.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest
from scipy.signal import find_peaks

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.takes.openface import load_openface
from puppeteer.takes.player import TakePlayer
from tests.openface_support import BLINKS, FPS, SECONDS, SMILES, real_recording, write_openface


def csv_columns(path):
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    rows = [r for r in rows if r.get(" face_id", "0").strip() == "0"]
    return {k.strip(): np.array([float(r[k]) for r in rows]) for k in rows[0]}


@pytest.fixture(scope="module")
def clip(openface_csv):
    return csv_columns(openface_csv)


@pytest.fixture(scope="module")
def take(openface_csv):
    return load_openface(openface_csv)


def face_trace(take, target, times):
    """The face state's level of ``target`` at each of ``times``, through the player."""
    player, state = TakePlayer(take), FaceState(take.space)
    out = []
    for t in times:
        player.apply(float(t), state)
        out.append(state.get(target))
    return np.array(out)


def test_every_frame_of_the_clip_is_imported(take, clip):
    assert take.n_frames == len(clip["timestamp"]) == int(SECONDS * FPS) + 1
    assert np.allclose(take.times, clip["timestamp"] - clip["timestamp"][0])
    assert take.header["source"]["kind"] == "openface"
    assert abs(take.fps - FPS) < 0.05


def peaks_in_the_face(take, clip, au, known=None):
    """Peaks of the CSV column are peaks of the face state, at the same times (and at ``known``)
    and at the same heights."""
    raw = clip[f"{au}_r"]
    ts = clip["timestamp"] - clip["timestamp"][0]
    grid = np.arange(0.0, ts[-1], 1.0 / (2 * take.fps))     # sample the face twice as densely as the clip
    face = face_trace(take, f"au:{au}", grid)
    scale = take.header["source"]["au_scale"]
    peaks, _ = find_peaks(raw, prominence=0.2 * scale)
    face_peaks, _ = find_peaks(face, prominence=0.2)
    assert len(peaks) >= 1 and len(face_peaks) == len(peaks)
    for csv_peak, face_peak in zip(peaks, face_peaks):
        assert abs(grid[face_peak] - ts[csv_peak]) <= 1.01 / take.fps   # within one frame of the clip
    if known is not None:
        assert np.allclose(ts[peaks], known, atol=0.5 / take.fps)
    at_frames = face_trace(take, f"au:{au}", ts[peaks])                 # and at the clip's own times,
    assert np.allclose(at_frames, raw[peaks] / scale)                   # exactly the clip's values
    return ts[peaks]


@pytest.mark.parametrize("au, known", [("AU45", BLINKS), ("AU12", SMILES)])
def test_blinks_and_smiles_appear_in_the_face_state_at_their_times(take, clip, au, known):
    peaks_in_the_face(take, clip, au, known)


def test_raw_output_is_on_the_0_to_5_scale_and_auto_sees_it(take, clip):
    assert take.header["source"]["au_scale"] == 5.0
    assert "AUxx_c" in take.header["source"]["au_scale_reason"]
    assert take.column("au:AU45").max() == pytest.approx(clip["AU45_r"].max() / 5)
    forced = load_openface(take.path, au_scale="1")
    assert forced.column("au:AU45").max() == 1.0                        # 3.5 on a 0..1 scale: clipped


def test_a_cleaned_file_is_on_the_0_to_1_scale_already_and_auto_sees_it(tmp_path, take):
    clean = load_openface(write_openface(tmp_path / "clean.csv", layout="clean"))
    assert clean.header["source"]["au_scale"] == 1.0
    assert "already divided by 5" in clean.header["source"]["au_scale_reason"]
    assert np.allclose(clean.column("au:AU45"), take.column("au:AU45"))
    forced = load_openface(tmp_path / "clean.csv", au_scale="5")
    assert np.allclose(forced.column("au:AU45"), take.column("au:AU45") / 5)


def test_gaze_and_head_pose_become_controls(take, clip):
    for name in ("gaze_x", "gaze_y", "head_yaw", "head_pitch", "head_roll"):
        column = take.column(name)
        assert column.min() >= -1 and column.max() <= 1 and np.ptp(column) > 0.05, name
    # centred head pose: the median pose of the clip faces the viewer
    assert abs(np.median(take.column("head_yaw"))) < 1e-9
    # turning the head right (OpenFace pose_Ry up) turns head_yaw towards the subject's right (down)
    assert np.corrcoef(take.column("head_yaw"), clip["pose_Ry"])[0, 1] < -0.99
    assert np.corrcoef(take.column("gaze_y"), clip["gaze_angle_y"] - clip["pose_Rx"])[0, 1] < -0.99


def test_lost_frames_are_held_and_only_the_chosen_face_is_read(tmp_path, take):
    path = write_openface(tmp_path / "full.csv", lost=(100, 130), second_face=True)
    lossy = load_openface(path)
    assert lossy.header["source"]["au_scale"] == 5.0 and lossy.n_frames == take.n_frames
    au45, clean = lossy.column("au:AU45"), take.column("au:AU45")
    assert np.array_equal(au45[:100], clean[:100])
    assert np.all(au45[100:130] == au45[99])            # held over from the last tracked frame
    assert au45[130] == clean[130]
    assert any("held over" in p for p in lossy.problems)
    other = load_openface(path, face=1)
    assert other.column("au:AU45").max() == 0.0
    with pytest.raises(UserError, match="no face_id 2; valid: 0, 1"):
        load_openface(path, face=2)


def test_the_real_recording_is_imported_frame_for_frame_on_its_own_scale():
    """The real 30 s recording (../shared): every frame, its blinks and its one smile on time, and
    auto sees that the cleaned file is divided by 5 already."""
    path = real_recording()
    clip, take = csv_columns(path), load_openface(path)
    assert take.n_frames == len(clip["timestamp"])
    assert np.allclose(take.times, clip["timestamp"] - clip["timestamp"][0])
    assert abs(take.fps - (len(clip["timestamp"]) - 1) / clip["timestamp"][-1]) < 1e-3
    assert take.header["source"]["au_scale"] == 1.0
    assert "already divided by 5" in take.header["source"]["au_scale_reason"]
    assert len(peaks_in_the_face(take, clip, "AU45")) >= 4          # the recording blinks several times
    raw, ts = clip["AU12_r"], clip["timestamp"] - clip["timestamp"][0]
    grid = np.arange(0.0, ts[-1], 1.0 / 120.0)      # its one smile is at its very start: where the maxima are
    face = face_trace(take, "au:AU12", grid)
    assert abs(grid[np.argmax(face)] - ts[np.argmax(raw)]) <= 1.0 / 58
    assert face.max() == pytest.approx(raw.max())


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


def test_bad_options_are_one_line_errors(openface_csv):
    with pytest.raises(UserError, match="valid: auto, 1, 5"):
        load_openface(openface_csv, au_scale="3")
    with pytest.raises(UserError, match="valid: centre, camera"):
        load_openface(openface_csv, head="up")
