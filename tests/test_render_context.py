"""Headless context and offscreen target: creation, errors, MSAA resolve and readback."""

from __future__ import annotations

import moderngl
import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.render import context as context_module
from puppeteer.render.background import Background
from puppeteer.render.context import OffscreenTarget, RenderUnavailable, headless_context


def test_headless_context_is_core_33_or_better(gl_ctx):
    assert gl_ctx.version_code >= 330
    assert gl_ctx.max_samples >= 4


def test_missing_egl_is_one_clear_line(monkeypatch):
    def fail(**kwargs):
        raise Exception("libEGL.so.1 not loaded\nmore detail")
    monkeypatch.setattr(context_module.moderngl, "create_standalone_context", fail)
    with pytest.raises(RenderUnavailable) as info:
        headless_context()
    message = str(info.value)
    assert "\n" not in message and "EGL" in message and "libEGL.so.1 not loaded" in message
    assert isinstance(info.value, UserError)


def test_bad_sizes_and_sample_counts_name_the_value(gl_ctx):
    with pytest.raises(UserError, match="0x10"):
        OffscreenTarget(gl_ctx, (0, 10))
    with pytest.raises(UserError, match="3.*valid: 0, 2, 4"):
        OffscreenTarget(gl_ctx, (8, 8), samples=3)


def test_read_image_is_top_row_first_and_sized(gl_ctx):
    bg = Background(gl_ctx)
    with OffscreenTarget(gl_ctx, (48, 32)) as target:
        bg.draw(target.fbo)
        image = target.read_image()
    bg.release()
    assert image.size == (48, 32) and image.mode == "RGB"
    pixels = np.asarray(image, dtype=float)
    assert pixels[0].mean() > pixels[-1].mean() + 20      # the backdrop is lighter at the top


def test_multisampled_target_and_rectangle_resolve(gl_ctx):
    with OffscreenTarget(gl_ctx, (32, 16), samples=4) as target:
        assert target.samples == 4 and target.fbo is not target.resolved
        target.resolved.use()
        gl_ctx.clear(0.0, 1.0, 0.0, 1.0)
        target.fbo.use()
        gl_ctx.clear(1.0, 0.0, 0.0, 1.0)
        target.resolve(rect=(4, 2, 10, 6))
        pixels = target.read_pixels(resolve=False)[::-1]   # back to GL's bottom-up rows
        red = pixels[..., 0] == 255
        assert red[2:8, 4:14].all() and red.sum() == 60    # exactly the rectangle
        target.resolve()
        assert (target.read_pixels(resolve=False)[..., 0] == 255).all()


def test_no_multisampling_draws_straight_into_the_resolved_buffer(gl_ctx):
    with OffscreenTarget(gl_ctx, (8, 8), samples=0) as target:
        assert target.fbo is target.resolved and target.samples == 0
        target.fbo.use()
        gl_ctx.clear(0.0, 0.0, 1.0, 1.0)
        assert (target.read_pixels()[..., 2] == 255).all()
        assert isinstance(target.fbo, moderngl.Framebuffer)


def test_sampleable_target_exposes_its_samples_and_still_resolves(gl_ctx):
    with OffscreenTarget(gl_ctx, (16, 8), samples=4, sampleable=True) as target:
        assert target.colour_texture is not None and target.colour_texture.samples == 4
        target.fbo.use()
        gl_ctx.clear(0.0, 0.0, 1.0, 1.0)
        assert (target.read_pixels()[..., 2] == 255).all()
    with OffscreenTarget(gl_ctx, (16, 8), samples=4) as plain:
        assert plain.colour_texture is None
