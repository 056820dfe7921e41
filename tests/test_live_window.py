"""``puppeteer live`` as a performer runs it: a window under Xvfb, a simulated fader, a show file,
a fixed number of frames and a screenshot; plus the no-display and offscreen command lines.

Each run is a child process (the window needs GLX, the test session holds an EGL context). The
fader is the simulated nanoKONTROL2's fader 1, mapped to both zygomatic majors: with it up the
mouth corners pull up and out, so the up-minus-down difference must sit in the mouth area.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from puppeteer.pipeline.camera import default_camera
from tests.headless import backdrop, foreground

ROOT = Path(__file__).resolve().parent.parent
SIZE = (480, 360)
RIG = '''device = "nanokontrol2"

[[map]]
control = "fader1"
targets = ["zygomatic_major_left", "zygomatic_major_right"]
'''


def live(args, env_extra=None, display=True, timeout=120):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    if display:
        env["DISPLAY"] = os.environ["DISPLAY"]
    env.update({"PYTHONPATH": str(ROOT), **(env_extra or {})})
    return subprocess.run([sys.executable, "-m", "puppeteer", "live", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=timeout)


def fader_show(folder: Path, level: float) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "rig.toml").write_text(RIG)
    (folder / "fader.txt").write_text(f"0.0 fader1 {level}\n0.1 fader1 {level}\n")
    show = folder / "show.toml"
    show.write_text(f'''title = "fader test"

[window]
size = "{SIZE[0]}x{SIZE[1]}"

[[device]]
url = "sim:nanokontrol2?pattern=script&script={folder / 'fader.txt'}"
mapping = "rig.toml"
label = "sim faders"

[blink]
auto = false            # the runs are compared pixel by pixel: no blink may fall into one of them
''')
    return show


@pytest.fixture(scope="module")
def shots(xvfb_display, tmp_path_factory):
    folder = tmp_path_factory.mktemp("live")
    out = {}
    runs = (("up", 1.0, []), ("up_bare", 1.0, ["--no-overlay"]), ("bare", 0.0, ["--no-overlay"]))
    for name, level, extra in runs:
        show = fader_show(folder / name, level)
        png = folder / f"{name}.png"
        result = live(["--config", str(show), "--frames", "40", "--screenshot", str(png), *extra])
        assert result.returncode == 0, result.stderr[-2000:]
        out[name] = np.asarray(Image.open(png).convert("RGB"), dtype=np.int16)
        assert out[name].shape == (SIZE[1], SIZE[0], 3)
    return out


def test_face_is_in_the_window(shots, gl_ctx):
    fg = foreground(shots["bare"], backdrop(gl_ctx, SIZE))
    centre = fg[SIZE[1] // 4: 3 * SIZE[1] // 4, SIZE[0] // 3: 2 * SIZE[0] // 3]
    assert centre.mean() > 0.9                      # the head fills the middle of the frame
    assert fg.mean() > 0.2


def test_overlay_text_is_drawn(shots):
    mask = np.abs(shots["up"] - shots["up_bare"]).max(axis=2) > 12
    rows, cols = np.nonzero(mask)
    assert mask.sum() > 3000
    assert cols.min() < 30 and rows.min() < 30 and cols.mean() < SIZE[0] / 2   # the top-left box
    box = shots["up"][rows.min():rows.max() + 1, cols.min():cols.max() + 1]
    bright = (box.min(axis=2) > 200).sum()           # light glyphs on the dark box
    assert bright > 300
    assert not mask[:, SIZE[0] * 3 // 4:].any()       # and nothing else changed


def test_fader_up_moves_the_mouth_area(shots, head):
    diff = np.abs(shots["up_bare"] - shots["bare"]).max(axis=2) > 10
    assert diff.sum() > 200
    camera = default_camera(head, SIZE)
    corners = np.array([head.landmarks[f"mouth_corner_{s}"] for s in ("right", "left")])
    px = camera.project(corners, SIZE)
    xs, ys = px[:, 0], SIZE[1] - px[:, 1]
    half_w = (xs.max() - xs.min()) * 0.75
    x0, x1 = xs.mean() - half_w, xs.mean() + half_w
    y0, y1 = ys.mean() - half_w, ys.mean() + half_w
    r, c = np.nonzero(diff)
    inside = (c >= x0) & (c <= x1) & (r >= y0) & (r <= y1)
    assert inside.mean() > 0.6, f"{inside.mean():.2f} of the change is around the mouth"


def test_no_display_is_one_line_suggesting_offscreen(tmp_path):
    result = live(["--frames", "1"], display=False)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "no display" in lines[0] and "--offscreen" in lines[0]


def test_offscreen_run_without_display_writes_the_frame_and_stats(tmp_path):
    show = fader_show(tmp_path / "s", 1.0)
    png = tmp_path / "off.png"
    result = live(["--config", str(show), "--offscreen", "--frames", "5", "--screenshot", str(png),
                   "--stats", "--size", "320x200"], display=False)
    assert result.returncode == 0, result.stderr[-2000:]
    assert Image.open(png).size == (320, 200)
    assert "fps" in result.stdout and "latency" in result.stdout


def test_offscreen_stats_as_json_at_a_render_scale(tmp_path, cli, monkeypatch):
    import json
    show = fader_show(tmp_path / "s", 1.0)
    png = tmp_path / "scaled.png"
    # in this process (the offscreen run through a fresh interpreter is the test above)
    monkeypatch.delenv("DISPLAY", raising=False)
    result = cli("live", "--config", str(show), "--offscreen", "--frames", "4", "--stats", "--json",
                 "--scale", "0.5", "--screenshot", str(png), "--size", "320x200")
    assert result.returncode == 0, result.stderr[-2000:]
    stats = json.loads(result.stdout.strip().splitlines()[-1])
    assert stats["frames"] == 4 and stats["scale"] == 0.5 and stats["aa"] == "fxaa"
    assert stats["size"] == [320, 200] and "solve" in stats["phases_ms"] and stats["renderer"]
    assert Image.open(png).size == (320, 200)                 # the frame at its own size


@pytest.mark.parametrize("args, words", [
    (["--screenshot", "x.png"], "needs --frames"), (["--frames", "0"], "at least 1"),
    (["--offscreen", "--frames", "1", "--size", "big"], "bad image size"),
    (["--offscreen", "--frames", "1", "--config", "nosuch.toml"], "cannot read show file"),
    (["--offscreen", "--frames", "1", "--msaa", "3"], "not a sample count"),
    (["--offscreen", "--frames", "1", "--json"], "needs --stats"),
    (["--frames", "1", "--screenshot", "/nonexistent/dir/x.png"], "no folder")])
def test_command_line_mistakes_are_one_line(args, words, cli, monkeypatch):
    # in this process, without a display as above (the fresh interpreters are the runs above)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.chdir(ROOT)
    result = cli("live", *args)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and words in result.stderr, result.stderr


FULLSCREEN_PROBE = """
from puppeteer.pipeline.surface import WindowSurface
from puppeteer.render.context import RenderUnavailable
s = WindowSurface((320, 200), vsync=False)
sizes = [s.size]
s.set_fullscreen(True)
sizes.append(s.size)
s.set_fullscreen(False)
sizes.append(s.size)
try:
    s.set_fullscreen(True, monitor=7)
    bad = "no error"
except RenderUnavailable as exc:
    bad = str(exc)
got = []
s.set_input_handler(got.append)
key, char, button, cursor, scroll, resize, focus = s.window._callbacks
import glfw
key(None, glfw.KEY_P, 0, glfw.PRESS, glfw.MOD_CONTROL)
key(None, glfw.KEY_F11, 0, glfw.RELEASE, 0)
button(None, glfw.MOUSE_BUTTON_LEFT, glfw.PRESS, 0)
scroll(None, 0.0, -1.0)
s.close()
print(sizes, bad, "|", [(e.kind, e.name, e.action, sorted(e.mods), e.y if e.kind == "scroll" else 0.0) for e in got])
"""


def test_fullscreen_fills_the_monitor_and_returns(xvfb_display):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    result = subprocess.run([sys.executable, "-c", FULLSCREEN_PROBE], cwd=ROOT, env=env,
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr[-2000:]
    out, _, inputs = result.stdout.strip().partition(" | ")
    sizes, _, bad = out.partition("] ")
    assert sizes == "[(320, 200), (640, 480), (320, 200)" and "no monitor 7" in bad and "valid: 0..0" in bad
    # glfw's callbacks arrive as glfw-free WindowInput records
    assert inputs == ("[('key', 'p', 'press', ['ctrl'], 0.0), ('key', 'f11', 'release', [], 0.0), "
                      "('button', 'left', 'press', [], 0.0), ('scroll', '', '', [], -1.0)]")
