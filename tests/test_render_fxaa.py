"""FXAA: it smooths the silhouette towards what 4x MSAA draws, touches only edge pixels, and the
antialiasing modes are named and checked."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.render.antialias import MODES, antialias, from_samples
from puppeteer.render.fxaa import EDGE, EDGE_MIN
from puppeteer.render.offscreen import OffscreenRenderer
from puppeteer.takes.render import choose_antialias
from tests.headless import backdrop, foreground

SIZE = (200, 240)


@pytest.fixture(scope="module")
def frames(gl_ctx, egg):
    """The front view drawn with no antialiasing, with FXAA, and with 4x MSAA."""
    out = {}
    for name, samples, fxaa in (("none", 0, False), ("fxaa", 0, True), ("msaa4", 4, False)):
        with OffscreenRenderer(egg, SIZE, samples=samples, ctx=gl_ctx, fxaa=fxaa) as r:
            out[name] = np.asarray(r.render(view="front"), dtype=int)
    return out


def fxaa_edges(image: np.ndarray, slack: float = 0.97) -> np.ndarray:
    """Pixels FXAA's early-exit test calls edges (a little generously: float rounding)."""
    luma = (image / 255.0) @ np.array([0.299, 0.587, 0.114])
    p = np.pad(luma, 1, mode="edge")
    cross = np.stack([p[1:-1, 1:-1], p[:-2, 1:-1], p[2:, 1:-1], p[1:-1, :-2], p[1:-1, 2:]])
    high, low = cross.max(axis=0), cross.min(axis=0)
    return high - low >= slack * np.maximum(EDGE_MIN, high * EDGE)


def test_fxaa_changes_only_edge_pixels_and_leaves_the_rest_as_drawn(frames):
    changed = np.abs(frames["fxaa"] - frames["none"]).max(axis=2) > 0
    assert changed.sum() > 100                                  # it does something
    assert not (changed & ~fxaa_edges(frames["none"])).any()   # only where FXAA sees an edge
    assert changed.mean() < 0.1                                 # a thin set, not a blur


def test_fxaa_brings_the_silhouette_close_to_msaa(gl_ctx, frames):
    """On the pixels MSAA blends along the silhouette, FXAA's colours are much nearer MSAA's than
    the aliased ones are."""
    background = backdrop(gl_ctx, SIZE)
    inside = foreground(frames["none"], background)
    blended = foreground(frames["msaa4"], background) != inside   # MSAA's edge band
    blended |= (np.abs(frames["msaa4"] - frames["none"]).max(axis=2) > 24) & fxaa_edges(frames["none"])
    assert blended.sum() > 50
    error = {name: np.abs(frames[name] - frames["msaa4"]).max(axis=2)[blended].mean() for name in ("none", "fxaa")}
    assert error["fxaa"] < 0.6 * error["none"], error


def test_fxaa_renders_the_same_pixels_twice(gl_ctx, egg, frames):
    with OffscreenRenderer(egg, SIZE, samples=0, ctx=gl_ctx, fxaa=True) as r:
        again = np.asarray(r.render(view="front"), dtype=int)
    assert np.array_equal(again, frames["fxaa"])


def test_modes_by_name_and_by_sample_count():
    assert antialias("fxaa").samples == 0 and antialias("fxaa").fxaa
    assert antialias(" MSAA4 ") == MODES["msaa4"] and not MODES["msaa4"].fxaa
    assert from_samples(4) is MODES["msaa4"] and from_samples(0) is MODES["none"] and from_samples(1) is MODES["none"]
    assert choose_antialias() is MODES["fxaa"] and choose_antialias(samples=2) is MODES["msaa2"]
    with pytest.raises(UserError, match=r"'fxa'.*valid: fxaa, msaa2, msaa2-fxaa, msaa4, msaa8, none"):
        antialias("fxa")
    with pytest.raises(UserError, match="unsupported --samples 3; valid: 0, 2, 4, 8"):
        from_samples(3)
    with pytest.raises(UserError, match="not both"):
        choose_antialias("fxaa", 4)
