"""The GLFW window under Xvfb: open, draw the same scene as headless, read pixels back, swap.

The window part runs in a child process (this module run as a script): libglvnd allows only one
of GLX and EGL current per thread, and the test session keeps a headless EGL context, just as
the live app (windows only) and ``puppeteer render`` (headless only) are separate processes.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from puppeteer.render.camera import Camera
from puppeteer.render.context import RenderUnavailable
from puppeteer.render.offscreen import OffscreenRenderer
from tests.headless import backdrop, foreground

SIZE = (128, 96)
ROOT = Path(__file__).resolve().parent.parent
GAZE = (0.4, 0.1)


def camera_for(mesh) -> Camera:
    return Camera.preset("three-quarter", mesh.vertices, aspect=SIZE[0] / SIZE[1])


def probe(out: str) -> None:
    """Child process: open windows, draw a frame into one, read it back, save it to ``out``."""
    from puppeteer.render.frame import FrameRenderer
    from puppeteer.render.scene import FaceScene
    from puppeteer.render.window import GlfwWindow
    from tests.headless import egg_head

    mesh = egg_head()
    with GlfwWindow(SIZE, title="puppeteer test", vsync=False) as window:
        assert window.framebuffer_size == SIZE and window.fbo.size == SIZE
        assert window.ctx.version_code >= 330
        scene = FaceScene(window.ctx, mesh)
        frames = FrameRenderer(window.ctx, window.framebuffer_size, samples=4)
        frames.render(scene, camera_for(mesh), scene.eyes.gaze_rotations(*GAZE), dst=window.fbo)
        raw = window.fbo.read(components=3, alignment=1)
        shown = np.frombuffer(raw, np.uint8).reshape(SIZE[1], SIZE[0], 3)[::-1]
        window.swap()
        window.poll_events()
        closes = [window.should_close]
        window.request_close()
        closes.append(window.should_close)
        frames.release()
        scene.release()
    second = GlfwWindow((48, 24), visible=False)       # GLFW starts again after the last close
    second.fbo.use()
    second.ctx.clear(0.0, 1.0, 0.0, 1.0)
    green = np.frombuffer(second.fbo.read(components=3), np.uint8).reshape(-1, 3)
    second.close()
    second.close()                                      # closing twice is harmless
    np.savez(out, shown=shown, closes=np.array(closes), green=green)


def test_window_draws_the_same_frame_as_headless(xvfb_display, egg, gl_ctx, tmp_path):
    out = tmp_path / "window.npz"
    result = subprocess.run([sys.executable, "-m", "tests.test_render_window", str(out)], cwd=ROOT,
                            capture_output=True, text=True, timeout=120,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert result.returncode == 0, result.stderr[-2000:]
    data = np.load(out)
    shown = data["shown"].astype(int)
    assert list(data["closes"]) == [False, True]
    assert (data["green"][:, 1] == 255).all() and (data["green"][:, 0] == 0).all()
    with OffscreenRenderer(egg, SIZE, ctx=gl_ctx) as headless:
        expected = np.asarray(headless.render(view=camera_for(egg), gaze=GAZE), dtype=int)
    assert foreground(shown, backdrop(gl_ctx, SIZE)).mean() > 0.15    # the head is in the window
    assert np.abs(shown - expected).max() <= 2                       # same code, same picture


def test_window_refuses_cleanly_while_headless_is_current(xvfb_display, gl_ctx):
    from puppeteer.render.window import GlfwWindow, egl_context_current

    assert egl_context_current()
    with pytest.raises(RenderUnavailable, match="separate processes") as info:
        GlfwWindow((32, 32))
    assert "\n" not in str(info.value)


def test_no_display_is_one_clear_line(monkeypatch):
    from puppeteer.render import window as window_module

    monkeypatch.setattr(window_module, "egl_context_current", lambda: False)
    monkeypatch.setattr(window_module.glfw, "init", lambda: False)
    with pytest.raises(RenderUnavailable, match="DISPLAY") as info:
        window_module.GlfwWindow((32, 32))
    assert "\n" not in str(info.value)


if __name__ == "__main__":
    probe(sys.argv[1])
