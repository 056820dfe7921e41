"""--expression, --au and --no-wrinkles on render and export: what they set, and their errors."""

from __future__ import annotations

import argparse

import numpy as np
import pytest
from PIL import Image

from puppeteer.cli import options
from puppeteer.cli.main import main
from puppeteer.errors import UserError
from puppeteer.face.controls import default_space
from puppeteer.face.rig import default_rig

SPACE = default_space()


def parse(*argv):
    parser = argparse.ArgumentParser()
    options.add_pose_arguments(parser)
    return options.state_from_args(parser.parse_args(list(argv)), SPACE)


def test_expression_and_au_items_fill_the_state():
    state = parse("--expression", "happiness=0.8,surprise=0.3", "--au", "AU12=1,AU6=0.6",
                  "--set", "expression:fear=0.2")
    assert state.expressions == {"happiness": 0.8, "surprise": 0.3, "fear": 0.2}
    assert state.action_units == {"AU12": 1.0, "AU6": 0.6}


def test_openface_names_and_scale_are_converted():
    assert parse("--au", "AU12_r=2.5").action_units == {"AU12": 0.5}
    assert parse("--au", "AU01=0.4").action_units == {"AU1": 0.4}
    assert parse("--au", "AU12=4", "--au-scale", "5").action_units == {"AU12": pytest.approx(0.8)}


@pytest.mark.parametrize("argv,message", [
    (["--expression", "happy=0.5"], r"unknown expression 'happy'; did you mean happiness\? valid: anger, disgust, fear, happiness, sadness, surprise"),
    (["--expression", "happiness=1.5"], r"level 1.5 for expression happiness is outside its range \[0, 1\]"),
    (["--expression", "happiness"], "malformed --expression item 'happiness'"),
    (["--au", "AU99=1"], "unknown action unit 'AU99'; valid: AU1, AU2, AU4,"),
    (["--au", "AU12=3"], r"outside its range \[0, 1\] \(for OpenFace's 0..5 use --au-scale 5\)"),
    (["--au", "AU12_r=7"], r"outside its range \[0, 5\] \(OpenFace scale\)"),
    (["--au", "AU12=-0.1"], r"level -0.1 for AU12 is outside its range \[0, 1\]"),
    (["--au", "AU12=1,"], "malformed --au value"),
])
def test_bad_items_are_one_line_errors_with_choices(argv, message):
    with pytest.raises(UserError, match=message) as info:
        parse(*argv)
    assert "\n" not in str(info.value)


def test_every_required_au_is_listed_in_the_error():
    with pytest.raises(UserError) as info:
        parse("--au", "AU3=1")
    for au in ("AU1", "AU27", "AU43", "AU45", "AU46"):
        assert f" {au}," in str(info.value) or f" {au} " in str(info.value)


def test_cli_exit_status_and_message(capsys, tmp_path):
    code = main(["render", "--out", str(tmp_path / "x.png"), "--expression", "joy=1"])
    err = capsys.readouterr().err
    assert code == 2 and "unknown expression 'joy'" in err and err.count("\n") == 1


def test_render_into_a_missing_folder_is_one_line_before_anything_is_drawn(capsys, tmp_path):
    code = main(["render", "--out", str(tmp_path / "no" / "x.png"), "--expression", "happiness=1"])
    err = capsys.readouterr().err
    assert code == 2 and f"no folder '{tmp_path / 'no'}'" in err and err.count("\n") == 1
    assert not (tmp_path / "no").exists()


def test_render_shows_an_expression(tmp_path, capsys):
    neutral, happy = tmp_path / "n.png", tmp_path / "h.png"
    assert main(["render", "--out", str(neutral), "--size", "96x96"]) == 0
    assert main(["render", "--out", str(happy), "--size", "96x96", "--expression", "happiness=1"]) == 0
    a, b = (np.asarray(Image.open(p), dtype=np.int16) for p in (neutral, happy))
    assert np.abs(a - b).sum(axis=2).max() > 30


def test_export_writes_corner_normals_at_wrinkle_feet(tmp_path, capsys):
    rig = default_rig(0)
    on, off = tmp_path / "on.obj", tmp_path / "off.obj"
    assert main(["export", "--obj", str(on), "--expression", "surprise=1"]) == 0
    assert main(["export", "--obj", str(off), "--expression", "surprise=1", "--no-wrinkles"]) == 0
    count = lambda path: sum(1 for line in path.read_text().splitlines() if line.startswith("vn "))   # noqa: E731
    assert count(off) == rig.mesh.n_vertices
    assert count(on) > rig.mesh.n_vertices
    faces = [line for line in on.read_text().splitlines() if line.startswith("f ")]
    assert len(faces) == rig.mesh.n_triangles
    assert "wrinkles on" in on.read_text() and "wrinkles off" in off.read_text()


def test_bench_reports_the_frame_with_and_without_wrinkles(capsys):
    import json
    from puppeteer import bench
    rig = default_rig(0)
    rows = bench.solve_rows([rig], 3)
    assert rows[0]["wrinkles"] and rows[0]["wrinkle_pairs"] == rig.wrinkle_field.size > 0
    assert rows[0]["median_ms"] > 0 and rows[0]["no_wrinkles_median_ms"] > 0
    plain = bench.solve_rows([rig], 3, wrinkles=False)
    assert not plain[0]["wrinkles"] and "no_wrinkles_median_ms" not in plain[0]
    json.dumps(rows)
