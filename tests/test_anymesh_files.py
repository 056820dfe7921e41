"""OBJ reading, landmark files, bad meshes and the `puppeteer rig` command (atomic RIGDIR, --face)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from anymesh_support import MP_LANDMARKS, MP_OBJ
from puppeteer.cli.main import main
from puppeteer.errors import UserError
from puppeteer.face.anymesh.fit import rig_face
from puppeteer.face.anymesh.landmark_file import check_range, load_landmarks, parse_landmarks, vocabulary
from puppeteer.face.anymesh.obj import load_obj, parse_obj


def test_obj_forms_polygons_negative_indices_and_comments():
    text = ("# a quad and a triangle\nv 0 0 0\nv 1 0 0 # trailing comment\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
            "f 1/1/1 2/1/1 3//1 4\ng part\nusemtl skin\nf -4 -2 -1\n")
    obj = parse_obj(text)
    assert obj.vertices.shape == (4, 3)
    assert obj.triangles.tolist() == [[0, 1, 2], [0, 2, 3], [0, 2, 3]]


@pytest.mark.parametrize("content,words", [
    (b"", "empty file"),
    (b"\x00\x01\x02binary", "binary"),
    (b"v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"),
    (b"f 1 2 3\n", "out of range"),
    (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "vertex index 9 out of range"),
    (b"v 0 zero 0\n", "bad vertex"),
    (b"# nothing\n", "no vertices"),
])
def test_obj_errors_are_one_line(tmp_path, content, words):
    path = tmp_path / "bad.obj"
    path.write_bytes(content)
    with pytest.raises(UserError, match=words) as err:
        load_obj(path)
    assert "\n" not in str(err.value)


def test_unreadable_obj(tmp_path):
    with pytest.raises(UserError, match="not found"):
        load_obj(tmp_path / "missing.obj")
    with pytest.raises(UserError, match="is a directory"):
        load_obj(tmp_path)


def _mp_text() -> str:
    return MP_LANDMARKS.read_text()


def test_missing_landmarks_are_named_with_the_valid_names():
    text = _mp_text().replace("nose_tip            = 4\n", "").replace("chin                = 152\n", "")
    with pytest.raises(UserError) as err:
        parse_landmarks(text, "l.toml")
    message = str(err.value)
    assert "missing landmarks nose_tip, chin" in message and "forehead_top" in message


def test_unknown_and_bad_landmarks():
    with pytest.raises(UserError, match="did you mean nose_tip"):
        parse_landmarks(_mp_text() + "nose_tipp = 3\n", "l.toml")
    with pytest.raises(UserError, match="must be a vertex index"):
        parse_landmarks(_mp_text().replace("= 152", "= -3"), "l.toml")
    with pytest.raises(UserError, match="units"):
        parse_landmarks(_mp_text() + '[mesh]\nunits = "furlong"\n', "l.toml")


def test_landmark_index_out_of_range():
    marks = load_landmarks(MP_LANDMARKS)
    with pytest.raises(UserError, match=r"chin = 152 is out of range; the mesh has 100 vertices"):
        check_range(marks, 100)


def test_vocabulary_is_the_mediapipe_files_names():
    assert set(vocabulary()) == set(load_landmarks(MP_LANDMARKS).indices)


def _mp():
    return load_obj(MP_OBJ), load_landmarks(MP_LANDMARKS)


def test_non_manifold_input():
    obj, marks = _mp()
    a, b = obj.triangles[0][:2]
    extra = np.vstack([obj.triangles, [[a, b, 300], [b, a, 301]]])
    with pytest.raises(UserError, match="non-manifold input: the edge between vertices"):
        rig_face(obj.vertices, extra, marks, "m.obj")


def test_degenerate_input():
    obj, marks = _mp()
    tris = obj.triangles.copy()
    tris[5, 2] = tris[5, 0]
    with pytest.raises(UserError, match="degenerate input"):
        rig_face(obj.vertices, tris, marks, "m.obj")
    flat = obj.vertices.copy()
    flat[obj.triangles[7]] = flat[obj.triangles[7][0]]
    with pytest.raises(UserError, match="degenerate input"):
        rig_face(flat, obj.triangles, marks, "m.obj")


def test_mirrored_mesh_is_refused():
    obj, marks = _mp()
    with pytest.raises(UserError, match="mirrored"):
        rig_face(obj.vertices * [-1.0, 1.0, 1.0], obj.triangles[:, ::-1], marks, "m.obj")


def test_mesh_in_metres_is_scaled_to_cm():
    obj, marks = _mp()
    face = rig_face(obj.vertices / 100.0, obj.triangles, marks, "m.obj")
    assert face.placement.scale == pytest.approx(100.0)
    width = np.ptp(face.mesh.vertices[:, 0])
    assert 12.0 < width < 18.0


def test_rig_command_writes_a_rigdir_that_every_command_takes(tmp_path, capsys):
    out = tmp_path / "mp"
    assert main(["rig", str(MP_OBJ), "--landmarks", str(MP_LANDMARKS), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["mesh.obj", "muscles.toml", "regions.txt", "rig.json"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]          # no leftovers
    doc = json.loads((out / "rig.json").read_text())
    assert doc["openings_cut"] == ["eye_right", "eye_left", "mouth"]
    assert main(["export", "--face", str(out), "--obj", str(tmp_path / "smile.obj"), "--expression", "happiness=1"]) == 0
    smile = load_obj(tmp_path / "smile.obj")
    rest = load_obj(out / "mesh.obj")
    assert smile.vertices.shape == rest.vertices.shape
    assert np.abs(smile.vertices - rest.vertices).max() > 0.2
    assert main(["render", "--face", str(out), "--out", str(tmp_path / "f.png"), "--size", "64x64"]) == 0
    assert (tmp_path / "f.png").stat().st_size > 0


def test_failed_rig_leaves_nothing_and_keeps_an_old_rigdir(tmp_path, capsys):
    out = tmp_path / "mp"
    bad = tmp_path / "bad.toml"
    bad.write_text(_mp_text().replace("chin                = 152", "chin                = 9999"))
    assert main(["rig", str(MP_OBJ), "--landmarks", str(bad), "--out", str(out)]) == 2
    assert "out of range" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == [bad]
    assert main(["rig", str(MP_OBJ), "--landmarks", str(MP_LANDMARKS), "--out", str(out)]) == 0
    before = (out / "rig.json").read_text()
    assert main(["rig", str(MP_OBJ), "--landmarks", str(bad), "--out", str(out)]) == 2
    assert (out / "rig.json").read_text() == before


def test_rig_refuses_a_directory_that_is_not_a_rig_and_face_needs_a_rigdir(tmp_path, capsys):
    other = tmp_path / "photos"
    other.mkdir()
    (other / "keep.txt").write_text("mine")
    assert main(["rig", str(MP_OBJ), "--landmarks", str(MP_LANDMARKS), "--out", str(other)]) == 2
    assert (other / "keep.txt").read_text() == "mine"
    assert main(["render", "--face", str(other), "--out", str(tmp_path / "x.png")]) == 2
    assert "not a rig directory: missing mesh.obj" in capsys.readouterr().err


@pytest.mark.parametrize("content,words", [
    (b"", "empty landmark file"),
    (b"\x89PNG\r\n\x1a\n\x00\x00", "binary"),
    (b"[landmarks\n", "TOML syntax error"),
    (b"title = 'x'\n", "no \\[landmarks\\] table"),
])
def test_bad_landmark_files(tmp_path, content, words):
    path = tmp_path / "l.toml"
    path.write_bytes(content)
    with pytest.raises(UserError, match=words):
        load_landmarks(path)


def test_two_landmarks_on_one_vertex():
    marks = parse_landmarks(_mp_text().replace("chin                = 152", "chin                = 4"), "l.toml")
    with pytest.raises(UserError, match="nose_tip and chin are the same vertex 4"):
        check_range(marks, 468)
