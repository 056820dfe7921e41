"""--face RIGDIR on the commands that pose or describe the face: live, play, bench, info and record (render and export in
test_anymesh_files.py), through the real command-line entry point."""

from __future__ import annotations

import json

import pytest

from anymesh_support import MP_LANDMARKS, MP_OBJ
from puppeteer.cli.main import main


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


def test_play_an_openface_take_on_the_imported_face(rigdir, tmp_path, capsys, openface_csv):
    shots = {}
    for name, face in (("imported", ["--face", str(rigdir)]), ("default", [])):
        shots[name] = tmp_path / f"{name}.png"
        assert main(["play", str(openface_csv), *face, "--offscreen", "--frames", "2", "--size", "96x96",
                     "--screenshot", str(shots[name])]) == 0
    assert _pixels(shots["imported"]) != _pixels(shots["default"])


def test_render_face_that_is_missing_names_the_way_to_make_one(tmp_path, capsys):
    assert main(["render", "--face", str(tmp_path / "nope"), "--out", str(tmp_path / "x.png")]) == 2
    assert "puppeteer rig MESH.obj" in capsys.readouterr().err


def test_info_describes_the_imported_face(rigdir, capsys):
    assert main(["info", "--face", str(rigdir), "--json"]) == 0
    imported = json.loads(capsys.readouterr().out)
    assert main(["info", "--json"]) == 0
    default = json.loads(capsys.readouterr().out)
    vertices = sum(1 for line in (rigdir / "mesh.obj").read_text().splitlines() if line.startswith("v "))
    assert imported["vertices"] == vertices != default["vertices"]
    assert imported["regions"][-1]["last"] == vertices - 1


def test_record_names_the_imported_face_in_the_take_header(rigdir, tmp_path, capsys):
    from puppeteer.face.anymesh.rigdir import face_rig
    from puppeteer.face.rig import default_rig
    from puppeteer.takes import format as fmt
    from puppeteer.takes.reader import load_take
    out = tmp_path / "take.jsonl"
    assert main(["record", "--face", str(rigdir), "--input", "sim:nanokontrol2?pattern=sweep", "--out", str(out),
                 "--duration", "0.3", "--quiet"]) == 0
    rig_id = load_take(out).header["rig"]
    assert rig_id == fmt.rig_identity(face_rig(rigdir)) != fmt.rig_identity(default_rig(0))


def test_arkit_out_of_the_imported_face(rigdir, tmp_path, capsys):
    """A rigged --face exports Live Link Face CSV and sends VMC like the default head."""
    import csv
    from pathlib import Path

    from puppeteer.face.arkit import arkit_table
    from puppeteer.face.anymesh.rigdir import face_rig
    from puppeteer.mapping.space import mapping_space
    from puppeteer.takes.livelink import COLUMNS
    clip = Path(__file__).parent / "data" / "livelink" / "S07-001-head.csv"
    out = tmp_path / "face.csv"
    assert main(["export", str(clip), "--face", str(rigdir), "--livelink", str(out)]) == 0
    with out.open(newline="") as fh:
        rows = list(csv.reader(fh))
    assert tuple(rows[0]) == COLUMNS and len(rows) == 11
    table = arkit_table(mapping_space(), face_rig(rigdir))
    driven = table.gains.any(axis=1)
    assert driven[table.names.index("jawOpen")] and driven[table.names.index("mouthSmileLeft")]
