"""Render scale: parsing, the dynamic-resolution rule on a fake clock, and the upscaled frame."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.render.camera import Camera
from puppeteer.render.frame import FrameRenderer
from puppeteer.render.scale import (
    AUTO,
    DynamicScale,
    parse_scale,
    quantise,
    scaled_size,
)
from puppeteer.render.scene import FaceScene
from tests.headless import backdrop, foreground

SIZE = (200, 120)


@pytest.mark.parametrize("text, value", [("0.75", 0.75), (" auto ", AUTO), (1, 1.0), (0.25, 0.25)])
def test_scales_parse(text, value):
    assert parse_scale(text) == value


@pytest.mark.parametrize("text", ["0.1", "1.5", "half", True, -1])
def test_bad_scales_name_the_range(text):
    with pytest.raises(UserError, match="0.25..1"):
        parse_scale(text)


def test_quantised_sizes():
    assert quantise(0.7) == 0.75 and quantise(0.1) == 0.25 and quantise(2.0) == 1.0
    assert scaled_size((1280, 720), 0.75) == (960, 540)
    assert scaled_size((3, 3), 0.25) == (1, 1)


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def frames(self, control: DynamicScale, count: int, seconds: float) -> float:
        for _ in range(count):
            self.now += seconds
            scale = control.observe(self.now)
        return scale


def test_slow_frames_lower_the_scale_and_fast_ones_raise_it_again():
    clock, control = FakeClock(), DynamicScale(fps=60, window=10)
    assert clock.frames(control, 10, 1 / 30) == 1.0            # judged only after a full window
    low = clock.frames(control, 1, 1 / 30)
    # twice the budget: pixels (scale squared) must halve, sqrt(1/2) = 0.71 -> 0.75 at most
    assert low <= 0.75 and control.changes == 1
    assert clock.frames(control, 5, 1 / 30) == low              # it waits a window after a change
    assert clock.frames(control, 80, 1 / 200) == 1.0            # room again: back up, step by step
    assert control.changes >= 3


def test_a_frame_time_inside_the_band_keeps_the_scale():
    clock, control = FakeClock(), DynamicScale(fps=60, window=8, headroom=0.8, start=0.75)
    assert clock.frames(control, 50, 0.9 / 60) == 0.75           # under budget, over 80 % of it
    assert control.changes == 0


def test_the_scale_stays_within_its_bounds():
    clock, control = FakeClock(), DynamicScale(fps=60, window=4, low=0.5)
    assert clock.frames(control, 200, 1.0) == 0.5                # however slow, never below low
    clock2, fast = FakeClock(), DynamicScale(fps=60, window=4, start=1.0)
    assert clock2.frames(fast, 100, 0.001) == 1.0                # never above full size


def test_one_outlier_does_not_move_the_scale():
    clock, control = FakeClock(), DynamicScale(fps=60, window=9)
    clock.frames(control, 8, 0.9 / 60)
    clock.frames(control, 1, 0.5)                                # one stall: the median ignores it
    assert clock.frames(control, 8, 0.9 / 60) == 1.0 and control.changes == 0


@pytest.mark.parametrize("upscale", ["catmull-rom", "bilinear"])
def test_scaled_frame_has_the_full_size_and_the_same_face(gl_ctx, egg, upscale):
    scene = FaceScene(gl_ctx, egg)
    cam = Camera.preset("front", egg.vertices, aspect=SIZE[0] / SIZE[1], margin=1.3)
    full = FrameRenderer(gl_ctx, SIZE, samples=0, fxaa=True)
    half = FrameRenderer(gl_ctx, SIZE, samples=0, fxaa=True, scale=0.5, upscale=upscale)
    full.render(scene, cam)
    rect = half.render(scene, cam)
    a, b = full.read_image(), half.read_image()
    assert b.size == SIZE and half.scale == 0.5 and rect is not None
    back = backdrop(gl_ctx, SIZE)
    mask_a, mask_b = foreground(a, back), foreground(b, back)
    assert mask_b.sum() == pytest.approx(mask_a.sum(), rel=0.08)  # the same silhouette, upscaled
    diff = np.abs(np.asarray(a, np.float32) - np.asarray(b, np.float32))
    assert diff[mask_a & mask_b].mean() < 12.0                    # and the same shading
    half.set_scale(1.0)
    half.render(scene, cam)
    assert np.array_equal(np.asarray(half.read_image()), np.asarray(a))   # full size: as drawn
    for obj in (full, half, scene):
        obj.release()


def test_a_software_rasteriser_gets_the_bilinear_upscale_and_bad_filters_are_refused(gl_ctx):
    from puppeteer.render.context import is_software
    frames = FrameRenderer(gl_ctx, SIZE, samples=0)
    soft = is_software(gl_ctx.info["GL_RENDERER"])
    assert frames.upscale == ("bilinear" if soft else "catmull-rom")
    frames.release()
    with pytest.raises(ValueError, match="catmull-rom, bilinear"):
        FrameRenderer(gl_ctx, SIZE, samples=0, upscale="lanczos")
