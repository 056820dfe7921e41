"""Frame composition: multisampling limited to the face's rectangle, nothing lost outside it."""

from __future__ import annotations

import numpy as np

from puppeteer.render.camera import Camera
from puppeteer.render.complexion import flush_weights
from puppeteer.render.frame import FrameRenderer, screen_rect
from puppeteer.render.scene import FaceScene
from tests.headless import backdrop, foreground

SIZE = (200, 120)


def test_face_lies_inside_the_multisampled_rectangle(gl_ctx, egg):
    scene = FaceScene(gl_ctx, egg)
    frames = FrameRenderer(gl_ctx, SIZE)
    for view in ("front", "three-quarter", "side"):
        cam = Camera.preset(view, egg.vertices, aspect=SIZE[0] / SIZE[1], margin=1.3)
        x, y, w, h = frames.render(scene, cam)
        assert w * h < 0.8 * SIZE[0] * SIZE[1]                  # smaller than the frame
        mask = foreground(frames.read_image(), backdrop(gl_ctx, SIZE))[::-1]   # GL rows
        rows, cols = np.nonzero(mask)
        assert mask.any()
        assert cols.min() >= x and cols.max() < x + w and rows.min() >= y and rows.max() < y + h
    frames.release()
    scene.release()


def test_face_off_screen_leaves_the_backdrop(gl_ctx, egg):
    scene = FaceScene(gl_ctx, egg)
    frames = FrameRenderer(gl_ctx, SIZE)
    cam = Camera.preset("front", egg.vertices, aspect=SIZE[0] / SIZE[1])
    frames.render(scene, cam)
    cam.target = cam.target + [500.0, 0.0, 0.0]                 # look far away from the head
    assert frames.render(scene, cam) is None
    assert not foreground(frames.read_image(), backdrop(gl_ctx, SIZE)).any()
    frames.release()
    scene.release()


def test_screen_rect_clips_and_falls_back():
    cam = Camera(target=np.zeros(3), distance=50.0, aspect=2.0, radius=10.0)
    lo, hi = np.array([-5.0, -5, -5]), np.array([5.0, 5, 5])
    x, y, w, h = screen_rect(cam, lo, hi, (200, 100))
    assert 0 <= x and x + w <= 200 and 0 <= y and y + h <= 100
    assert abs((x + w / 2) - 100) <= 1 and abs((y + h / 2) - 50) <= 1
    behind = screen_rect(cam, lo + [0, 0, 60], hi + [0, 0, 60], (200, 100))
    assert behind == (0, 0, 200, 100)                           # a corner behind the camera


def test_flush_is_on_cheeks_and_nose_not_forehead(egg):
    w = flush_weights(egg.vertices, {"cheek_left": np.array([4.0, 0.0, 7.0]), "nose_tip": np.array([0.0, 0.0, 10.0])})
    assert w.dtype == np.float32 and w.shape == (egg.n_vertices,)
    nearest = lambda p: int(np.argmin(np.linalg.norm(egg.vertices - p, axis=1)))  # noqa: E731
    assert w[nearest([3.0, -0.6, 8.0])] > 0.3
    assert w[nearest([0.0, 0.0, 10.0])] > 0.3
    assert w[nearest([0.0, 10.0, 5.0])] < 0.01
    assert not flush_weights(egg.vertices, {}).any()
