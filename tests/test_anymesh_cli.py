"""--face RIGDIR on the commands that pose the face: live, play and bench (render and export in
test_anymesh_files.py), through the real command-line entry point."""

from __future__ import annotations

import json

import pytest

from anymesh_support import MP_LANDMARKS, MP_OBJ
from puppeteer.cli.main import main
from takes_support import OPENFACE


def _pixels(path) -> bytes:
    from PIL import Image
    return Image.open(path).convert("RGB").tobytes()


@pytest.fixture(scope="module")
def rigdir(tmp_path_factory):
    out = tmp_path_factory.mktemp("anymesh") / "mp"
    assert main(["rig", str(MP_OBJ), "--landmarks", str(MP_LANDMARKS), "--out", str(out)]) == 0
    return out


def test_bench_measures_the_imported_face(rigdir, capsys):
    assert main(["bench", "--face", str(rigdir), "--repeat", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    vertices = sum(1 for line in (rigdir / "mesh.obj").read_text().splitlines() if line.startswith("v "))
    assert [r["vertices"] for r in report["solve"]] == [vertices]
    assert report["table1"]["vertices"] == vertices


def test_bench_face_with_lod_is_a_user_error(rigdir, capsys):
    assert main(["bench", "--face", str(rigdir), "--lod", "1", "--repeat", "1"]) == 2
    assert "--lod is for the default head" in capsys.readouterr().err


def test_live_offscreen_performs_the_imported_face(rigdir, tmp_path, capsys):
    shots = {}
    for name, face in (("imported", ["--face", str(rigdir)]), ("default", [])):
        shots[name] = tmp_path / f"{name}.png"
        assert main(["live", *face, "--offscreen", "--frames", "2", "--size", "96x96",
                     "--screenshot", str(shots[name])]) == 0
    assert _pixels(shots["imported"]) != _pixels(shots["default"])


def test_play_an_openface_take_on_the_imported_face(rigdir, tmp_path, capsys):
    shots = {}
    for name, face in (("imported", ["--face", str(rigdir)]), ("default", [])):
        shots[name] = tmp_path / f"{name}.png"
        assert main(["play", str(OPENFACE), *face, "--offscreen", "--frames", "2", "--size", "96x96",
                     "--screenshot", str(shots[name])]) == 0
    assert _pixels(shots["imported"]) != _pixels(shots["default"])


def test_render_face_that_is_missing_names_the_way_to_make_one(tmp_path, capsys):
    assert main(["render", "--face", str(tmp_path / "nope"), "--out", str(tmp_path / "x.png")]) == 2
    assert "puppeteer rig MESH.obj" in capsys.readouterr().err
