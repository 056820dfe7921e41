"""A broken show or mapping file on the command line: one line on stderr, exit status 2, no traceback.

Run through the real entry point in a fresh interpreter (``python -m puppeteer``), as a user runs it.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from puppeteer import resources

ROOT = Path(__file__).resolve().parents[1]
SHOW = resources.config_path("shows", "demo.toml").read_text(encoding="utf-8")
MAPPING = resources.config_path("mappings", "nanokontrol2.toml").read_text(encoding="utf-8")


def puppeteer(*argv: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "puppeteer", *map(str, argv)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


def assert_one_line_exit_2(result: subprocess.CompletedProcess, path: Path, words: str) -> None:
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr, result.stderr
    assert result.stderr.startswith(f"{path}:") or f" {path}:" in result.stderr, result.stderr
    assert words in result.stderr, result.stderr


@pytest.mark.parametrize("data, words", [
    (SHOW.encode()[: len(SHOW) // 2] + b" = ", "TOML syntax error"),
    (b"\x89PNG\r\n\x1a\n\x00\x00", "binary data"),
    (SHOW.replace("[window]", "[window]\nsizee = 1").encode(), "unknown key 'sizee' in [window]"),
])
def test_live_with_a_broken_show(tmp_path, data, words):
    show = tmp_path / "broken.toml"
    show.write_bytes(data)
    result = puppeteer("live", "--config", show, "--offscreen", "--frames", "1", cwd=tmp_path)
    assert_one_line_exit_2(result, show, words)


def test_live_with_a_show_whose_mapping_is_broken(tmp_path):
    mapping = tmp_path / "rig.toml"
    mapping.write_text(MAPPING.replace('control = "fader1"', "control = [1]", 1))
    show = tmp_path / "show.toml"
    show.write_text('[[device]]\nurl = "sim:nanokontrol2?pattern=sweep"\nmapping = "rig.toml"\n')
    result = puppeteer("live", "--config", show, "--offscreen", "--frames", "1", cwd=tmp_path)
    line = next(i for i, text in enumerate(mapping.read_text().splitlines(), 1) if "control = [1]" in text)
    assert_one_line_exit_2(result, mapping, f"{mapping}:{line}:1: map[1].control:")


def test_record_with_a_broken_show(tmp_path):
    show = tmp_path / "show.toml"
    show.write_bytes(b"# caf\xe9\n" + SHOW.encode())
    result = puppeteer("record", "--out", tmp_path / "take", "--config", show, "--duration", "0.1", cwd=tmp_path)
    assert_one_line_exit_2(result, show, f"{show}:1:6: not UTF-8 text")
    assert not (tmp_path / "take").exists()


def test_simulate_with_an_empty_mapping(tmp_path):
    mapping = tmp_path / "empty.toml"
    mapping.write_text("# nothing yet\n")
    result = puppeteer("simulate", "nanokontrol2", "--mapping", mapping, "--seconds", "0.1", cwd=tmp_path)
    assert_one_line_exit_2(result, mapping, "empty mapping file")


def test_rig_with_a_broken_landmark_file(tmp_path):
    from tests.anymesh_support import MP_LANDMARKS, MP_OBJ
    marks = tmp_path / "l.toml"
    marks.write_text(MP_LANDMARKS.read_text(encoding="utf-8").replace("[landmarks]", "[landmarks]\nnose_tipp = 1"))
    result = puppeteer("rig", MP_OBJ, "--landmarks", marks, "--out", tmp_path / "rig", cwd=tmp_path)
    assert_one_line_exit_2(result, marks, "unknown landmark 'nose_tipp' in [landmarks]; did you mean nose_tip?")
    assert not (tmp_path / "rig").exists()


def test_render_a_rig_whose_muscles_file_is_broken(tmp_path, cli):
    from tests.anymesh_support import MP_LANDMARKS, MP_OBJ
    rig = tmp_path / "rig"
    # the rig folder is made in this process (the rig command's own run through the entry point
    # is the test above); the broken render is the fresh interpreter's
    assert cli("rig", MP_OBJ, "--landmarks", MP_LANDMARKS, "--out", rig).returncode == 0
    muscles = rig / "muscles.toml"
    text = muscles.read_text(encoding="utf-8")
    muscles.write_text(text[: text.index("zone_angle = ") + len("zone_angle = ")])
    result = puppeteer("render", "--face", rig, "--out", tmp_path / "x.png", cwd=tmp_path)
    lines = muscles.read_text(encoding="utf-8").splitlines()
    assert_one_line_exit_2(result, muscles, f"{muscles}:{len(lines)}:{len(lines[-1]) + 1}: TOML syntax error")
    assert not (tmp_path / "x.png").exists()


HEAVY = ("puppeteer.render.scene", "puppeteer.face.rig", "puppeteer.face.lips", "scipy.optimize", "scipy.sparse")


def test_a_broken_show_is_told_before_the_face_and_the_renderers_are_loaded(tmp_path):
    # what a mistyped show costs before its one line: reading and checking it loads neither the
    # face model nor the renderers (a second of imports on a slow host)
    show = tmp_path / "broken.toml"
    show.write_text(SHOW.replace("[window]", "[window]\nsizee = 1"))
    code = ("import runpy, sys\n"
            f"sys.argv = ['puppeteer', 'live', '--config', {str(show)!r}, '--offscreen', '--frames', '1']\n"
            "try:\n    runpy.run_module('puppeteer', run_name='__main__')\n"
            "except SystemExit as exc:\n    print('exit', exc.code)\n"
            f"print(*[m for m in {HEAVY!r} if m in sys.modules])\n")
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert "unknown key 'sizee' in [window]" in done.stderr, done.stderr
    assert done.stdout.splitlines() == ["exit 2", ""], done.stdout
