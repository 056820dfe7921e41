"""The mouth's controls through the command line, on the real default rig: info shows the lip
surface and jaw, render and export pose them, bench solves them with the muscles."""

from __future__ import annotations

import json

import numpy as np
from PIL import Image

from puppeteer import bench
from puppeteer.cli.main import main
from puppeteer.face.rig import default_rig


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_info_lists_the_mouth_controls_as_solved_and_the_lip_surface(capsys):
    code, out, _ = run(capsys, "info", "--json")
    data = json.loads(out)
    assert code == 0 and {"orbicularis_oris", "jaw_open"} <= set(data["solved"])
    assert data["lips"]["grid"] == [24, 6] and data["lips"]["fit_error_cm"]["max"] < 0.06
    code, out, _ = run(capsys, "info")
    assert "*jaw_open" in out and "24 x 6 B-spline" in out


def test_render_sets_the_jaw(capsys, tmp_path):
    paths = {}
    for level in ("0", "1"):
        paths[level] = tmp_path / f"jaw{level}.png"
        code, _, err = run(capsys, "render", "--out", str(paths[level]), "--size", "160x160",
                           "--set", f"jaw_open={level}")
        assert code == 0 and "not moved" not in err
    closed = np.asarray(Image.open(paths["0"]), dtype=int)
    opened = np.asarray(Image.open(paths["1"]), dtype=int)
    changed = np.abs(opened - closed).sum(axis=2) > 30
    rows = np.nonzero(changed)[0]
    assert changed.sum() > 100 and rows.mean() > 0.55 * 160      # the lower face changed


def test_export_poses_lips_and_jaw(capsys, tmp_path):
    path = tmp_path / "face.obj"
    code, _, err = run(capsys, "export", "--obj", str(path), "--set", "jaw_open=0.5,orbicularis_oris=0.4")
    assert code == 0 and "not moved" not in err
    lines = [ln for ln in path.read_text().splitlines() if ln.startswith("v ")]
    vertices = np.array([[float(x) for x in ln.split()[1:]] for ln in lines])
    want = default_rig(0).solve({"jaw_open": 0.5, "orbicularis_oris": 0.4})
    np.testing.assert_allclose(vertices, want, atol=1e-5)


def test_bench_solves_every_control_with_the_lips(capsys):
    rig = default_rig(0)
    row = bench.solve_rows([rig], repeat=3)[0]
    assert row["controls"] == len(rig.controls) and row["auxiliary_points"] == 144
    assert {"orbicularis_oris", "jaw_open"} <= set(rig.controls)
