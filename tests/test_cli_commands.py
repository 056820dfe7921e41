"""puppeteer info / export / bench through the real entry point, on a small stand-in rig.

The stand-in is a synthetic region-ordered patch with random muscles that carry the real muscle
names, so the real control space (and --set) applies unchanged and the tests stay fast.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from puppeteer.cli.main import main
from puppeteer.face import reference
from puppeteer.face import rig as face_rig
from puppeteer.face.controls import default_space
from puppeteer.face.mesh import REGIONS

NAMES = [c.name for c in default_space().controls if c.kind == "vector"]


@pytest.fixture
def rigs(monkeypatch):
    built: dict[int, face_rig.FaceRig] = {}

    def fake_default_rig(lod: int = 0) -> face_rig.FaceRig:
        if lod not in built:
            mesh = reference.synthetic_face(12 + 6 * lod, 10 + 6 * lod, lod=lod)
            muscles = reference.random_muscles(np.random.default_rng(lod), mesh, len(NAMES), names=NAMES)
            built[lod] = face_rig.FaceRig(mesh, muscles)
        return built[lod]

    monkeypatch.setattr(face_rig, "default_rig", fake_default_rig)
    return fake_default_rig


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_info_json(rigs, capsys):
    code, out, _ = run(capsys, "info", "--json")
    assert code == 0
    data = json.loads(out)
    rig = rigs(0)
    assert data["vertices"] == rig.mesh.n_vertices and data["triangles"] == rig.mesh.n_triangles
    assert [m["name"] for m in data["muscles"]] == NAMES
    for r in data["regions"]:
        assert REGIONS[r["number"]] == r["name"]
        assert np.all(rig.mesh.region[r["first"]:r["last"] + 1] == r["number"])
        assert r["count"] == np.count_nonzero(rig.mesh.region == r["number"])
    assert data["subregions"] == {k: int(v.sum()) for k, v in rig.mesh.subregions.items()}
    assert {c["name"] for c in data["controls"]} == set(default_space().names)


def test_info_text_lists_regions_muscles_and_controls(rigs, capsys):
    code, out, _ = run(capsys, "info", "--lod", "1")
    assert code == 0
    rig = rigs(1)
    assert str(rig.mesh.n_vertices) in out and "level of detail 1" in out
    first, last = rig.mesh.region_ranges["left_upper_face"]
    assert "left_upper_face" in out and f"{first} .. {last}" in out
    for name in default_space().names:
        assert name in out


def test_export_obj_is_the_posed_mesh_with_normals_and_groups(rigs, capsys, tmp_path):
    path = tmp_path / "face.obj"
    code, out, _ = run(capsys, "export", "--obj", str(path), "--set", f"{NAMES[0]}=0.8,{NAMES[5]}=0.4",
                       "--combine", "sequential")
    assert code == 0 and "wrote" in out
    rig = rigs(0)
    want = rig.solve({NAMES[0]: 0.8, NAMES[5]: 0.4}, "sequential")
    assert np.abs(want - rig.mesh.vertices).max() > 1e-3, "the levels must move the stand-in"
    lines = path.read_text().splitlines()
    v = np.array([list(map(float, line.split()[1:])) for line in lines if line.startswith("v ")])
    vn = np.array([list(map(float, line.split()[1:])) for line in lines if line.startswith("vn ")])
    faces = [line for line in lines if line.startswith("f ")]
    np.testing.assert_allclose(v, want, atol=1e-6)
    np.testing.assert_allclose(vn, rig.normals(want), atol=1e-5)
    assert len(faces) == rig.mesh.n_triangles
    groups = [line.split()[1] for line in lines if line.startswith("g ")]
    assert groups and set(groups) <= set(REGIONS.values()) and len(groups) == len(set(groups))
    tris = np.array([[int(p.split("//")[0]) - 1 for p in f.split()[1:]] for f in faces])
    assert sorted(map(tuple, tris.tolist())) == sorted(map(tuple, rig.mesh.triangles.tolist()))


def test_export_rig_json_round_trips(rigs, capsys, tmp_path):
    path = tmp_path / "rig.json"
    code, _, _ = run(capsys, "export", "--rig", str(path))
    assert code == 0
    doc = json.loads(path.read_text())
    assert doc["format"] == "puppeteer-rig" and doc["units"] == "cm"
    rig = rigs(0)
    again = face_rig.rig_from_document(doc)
    np.testing.assert_array_equal(again.mesh.vertices, rig.mesh.vertices)
    np.testing.assert_array_equal(again.mesh.region, rig.mesh.region)
    levels = np.random.default_rng(0).random(len(NAMES))
    np.testing.assert_array_equal(again.solve(levels), rig.solve(levels))


@pytest.mark.parametrize("argv, words", [
    (["export", "--obj", "x.obj", "--set", "zygomatic=0.5"], "unknown face control 'zygomatic'"),
    (["export", "--obj", "x.obj", "--set", f"{NAMES[0]}=1.5"], "is outside its range [0, 1]"),
    (["export", "--obj", "x.obj", "--set", f"{NAMES[0]}"], "malformed --set item"),
    (["export", "--obj", "x.obj", "--combine", "mixed"], "unknown --combine 'mixed'"),
    (["export", "--obj", "x.obj", "--dc", "0"], "step dc 0.0 must be a number greater than 0"),
    (["export"], "nothing to export"),
    (["export", "--obj", "/nonexistent-dir/x.obj"], "cannot write /nonexistent-dir/x.obj"),
    (["bench", "--repeat", "0"], "--repeat 0 must be at least 1"),
])
def test_user_errors_are_one_line_exit_2(rigs, capsys, tmp_path, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert words in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "x.obj").exists()


def test_argparse_errors_are_one_line_too(rigs, capsys):
    with pytest.raises(SystemExit) as info:
        main(["info", "--lod", "9"])
    assert info.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_export_notes_controls_the_rig_does_not_move(rigs, capsys, tmp_path):
    code, _, err = run(capsys, "export", "--obj", str(tmp_path / "f.obj"), "--set", "jaw_open=0.5")
    assert code == 0 and "not moved by this rig: jaw_open" in err


def test_bench_json_reports_every_lod_and_the_four_table_rows(rigs, capsys):
    code, out, _ = run(capsys, "bench", "--json", "--repeat", "3")
    assert code == 0
    report = json.loads(out)
    rows = report["solve"]
    assert [r["lod"] for r in rows] == [0, 1, 2]
    assert [r["vertices"] for r in rows] == [rigs(lod).mesh.n_vertices for lod in (0, 1, 2)]
    for r in rows:
        assert 0 < r["p10_ms"] <= r["median_ms"] <= r["p90_ms"]
        assert r["us_per_vertex"] == pytest.approx(r["median_ms"] * 1e3 / r["vertices"])
    table = report["table1"]
    assert [r["name"] for r in table["rows"]] == ["before", "cut-off", "all-5", "project"]
    assert table["rows"][0]["ratio"] == 1.0
    assert [r["paper_fps"] for r in table["rows"][:3]] == [20.5, 30.5, 35.0]
    assert table["agreement_cm"] < 1e-5  # the four implementations compute the same face


def test_bench_text(rigs, capsys):
    code, out, _ = run(capsys, "bench", "--repeat", "2", "--lod", "0")
    assert code == 0
    assert "Table 1" in out and "20.5 fps" in out and "(d) this project's vectorised solver" in out
