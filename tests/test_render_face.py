"""The skin renderer: the head in frame, changes where vertices move, MSAA, openings, tint."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.render.camera import VIEWS, Camera
from puppeteer.render.lights import Studio
from puppeteer.render.offscreen import OffscreenRenderer, parse_size, render_image
from puppeteer.errors import UserError
from tests.headless import EYE_X, EYE_Y, MOUTH_Y, backdrop, foreground, surface_z, to_image_xy

SIZE = (160, 200)


@pytest.fixture(scope="module")
def render_mesh(egg):
    return egg


@pytest.fixture(scope="module")
def background(gl_ctx):
    return backdrop(gl_ctx, SIZE)


@pytest.mark.parametrize("view", list(VIEWS))
def test_head_is_in_frame_and_centred(renderer, background, view):
    mask = foreground(renderer.render(view=view), background)
    rows, cols = np.nonzero(mask)
    assert mask.mean() > 0.2                                   # a egg, not a speck
    assert rows.min() > 0 and cols.min() > 0                   # nothing cut by the frame
    assert rows.max() < SIZE[1] - 1 and cols.max() < SIZE[0] - 1
    centre = np.array([cols.mean() / SIZE[0], rows.mean() / SIZE[1]])
    np.testing.assert_allclose(centre, [0.5, 0.5], atol=0.06)
    # The preset frames the bounds: the head fills most of the tighter image axis.
    extent = np.array([np.ptp(cols) / SIZE[0], np.ptp(rows) / SIZE[1]])
    assert extent.max() > 0.75


def test_image_differs_only_where_vertices_moved(renderer, egg):
    moved = egg.vertices.copy()
    cheek = (egg.vertices[:, 0] > 4.5) & (egg.vertices[:, 2] > 0) & (np.abs(egg.vertices[:, 1] + 1) < 2)
    moved[cheek] += egg.vertices[cheek] * [0.0, 0.0, 0.12]      # the left cheek swells
    camera = renderer.camera("front")
    a = np.asarray(renderer.render(egg.vertices, view=camera), dtype=np.int16)
    b = np.asarray(renderer.render(moved, view=camera), dtype=np.int16)
    changed = np.abs(a - b).max(axis=2) > 2
    assert changed.sum() > 30
    xy = to_image_xy(camera, egg.vertices[cheek], SIZE)
    rows, cols = np.nonzero(changed)
    # Every changed pixel lies near the moved vertices (their one-ring adds a few pixels).
    assert cols.min() >= xy[:, 0].min() - 12 and rows.min() >= xy[:, 1].min() - 12
    assert rows.max() <= xy[:, 1].max() + 12
    assert not changed[:, : SIZE[0] // 2].any()                 # the right half is untouched


def test_rendering_is_deterministic(renderer):
    a = np.asarray(renderer.render(view="three-quarter", gaze=(0.3, -0.2)))
    b = np.asarray(renderer.render(view="three-quarter", gaze=(0.3, -0.2)))
    assert np.array_equal(a, b)


def _edge_mixing(image, background):
    """Fraction of silhouette pixels whose colour lies strictly between backdrop and skin."""
    img = np.asarray(image, dtype=float)
    mask = foreground(image, background)
    mixed = total = 0
    for row in range(20, SIZE[1] - 20, 3):
        cols = np.flatnonzero(mask[row])
        if len(cols) < 10:
            continue
        for edge, inward in ((cols[0], 3), (cols[-1], -3)):
            b = background[row, edge].astype(float)
            f = img[row, edge + inward]
            t = np.dot(img[row, edge] - b, f - b) / max(np.dot(f - b, f - b), 1e-9)
            total += 1
            mixed += 0.12 < t < 0.88
    return mixed / total


def test_msaa_gives_intermediate_edge_pixels(gl_ctx, egg, background):
    with OffscreenRenderer(egg, SIZE, samples=0, ctx=gl_ctx) as plain:
        aliased = _edge_mixing(plain.render(), background)
    with OffscreenRenderer(egg, SIZE, samples=4, ctx=gl_ctx) as msaa:
        assert msaa.frames.target.samples == 4
        smooth = _edge_mixing(msaa.render(), background)
    assert smooth > 0.4 and smooth > 3 * aliased


@pytest.mark.parametrize("view", ["front", "three-quarter"])
def test_openings_show_a_dark_warm_interior_never_the_background(renderer, background, view):
    camera = renderer.camera(view)
    image = np.asarray(renderer.render(view=camera), dtype=int)
    mouth = to_image_xy(camera, [[0.0, MOUTH_Y, surface_z(0.0, MOUTH_Y)]], SIZE)[0]
    col, row = int(round(mouth[0])), int(round(mouth[1]))
    window = np.s_[row: row + 1, col - 3: col + 4]
    patch = image[window].reshape(-1, 3)
    assert foreground(image[window], background[window]).all()
    assert (patch.max(axis=1) < 90).all()                       # dark
    assert (patch[:, 0] > patch[:, 2]).all()                    # warm: more red than blue


def test_lips_and_brows_take_their_tint(renderer):
    camera = renderer.camera("front")
    image = np.asarray(renderer.render(view=camera), dtype=float)
    lip, cheek, brow = to_image_xy(camera, [
        [1.5, MOUTH_Y + 0.55, surface_z(1.5, MOUTH_Y + 0.55)],
        [5.0, MOUTH_Y + 0.55, surface_z(5.0, MOUTH_Y + 0.55)],
        [EYE_X, EYE_Y + 1.6, surface_z(EYE_X, EYE_Y + 1.6)]], SIZE).round().astype(int)
    px = lambda p: image[p[1], p[0]]  # noqa: E731
    redness = lambda c: c[0] / (c[1] + 1)  # noqa: E731
    assert redness(px(lip)) > redness(px(cheek)) * 1.08
    assert px(brow).sum() < 0.75 * px(cheek).sum()


def test_output_is_srgb_encoded(renderer, background):
    top = Studio().background_top
    # The backdrop's top centre: the gradient's top colour, dimmed a little by the vignette, in
    # sRGB; a missing encode would put it near (top ** 2.2), far darker.
    pixel = background[0, SIZE[0] // 2] / 255.0
    assert np.all(pixel > np.asarray(top) * 0.8) and np.all(pixel <= np.asarray(top) + 0.01)


def test_render_image_one_call_and_errors(egg):
    image = render_image(egg, size=(64, 80), view="side", gaze=(0.5, 0.0))
    assert image.size == (64, 80)
    with pytest.raises(UserError, match="front"):
        render_image(egg, size=(64, 80), view="top")
    assert parse_size("1280x720") == (1280, 720)
    for bad in ("1280", "0x10", "axb", "99999x2"):
        with pytest.raises(UserError, match="WxH"):
            parse_size(bad)


def test_update_checks_the_vertex_count(renderer, egg):
    with pytest.raises(ValueError, match=str(egg.n_vertices)):
        renderer.scene.update(egg.vertices[:-1])
    renderer.scene.update(egg.vertices)
    assert isinstance(renderer.camera("side"), Camera)



def test_wrinkle_triangles_get_their_own_program_and_the_same_pixels(gl_ctx, egg):
    """Only triangles with a facet weight at a corner are drawn with the WRINKLES program, and the
    picture is the one that program gives drawn over every triangle."""
    facets = np.zeros(egg.n_vertices)
    patch = (egg.vertices[:, 0] > 2.0) & (egg.vertices[:, 2] > 0) & (np.abs(egg.vertices[:, 1]) < 2.0)
    facets[patch] = 1.0
    with OffscreenRenderer(egg, SIZE, samples=0, ctx=gl_ctx) as r:
        camera = r.camera("front")
        plain = np.asarray(r.render(view=camera), dtype=int)
        face = r.scene.face
        assert face.n_plain == egg.n_triangles
        split = np.asarray(r.render(facets=facets, view=camera), dtype=int)
        wrinkled = egg.n_triangles - face.n_plain
        assert wrinkled == int((facets[np.asarray(egg.triangles)] > 0).any(axis=1).sum())
        assert 0 < wrinkled < egg.n_triangles
        face.n_plain = 0                       # the same facets again: every triangle WRINKLES
        reference = np.asarray(r.render(facets=facets, view=camera), dtype=int)
    assert (np.abs(split - plain).max(axis=2) > 1).sum() > 50   # the patch is relit
    assert np.array_equal(split, reference)


def test_triangles_the_brow_band_cannot_reach_skip_it_with_the_same_pixels(gl_ctx, egg):
    from puppeteer.render.face_renderer import browless_triangles
    tint = np.array([[0, 4, 0], [0, 4, 0], [0, 1.2, 0], [0, -4, 0], [0, 0.5, 0], [0, -4, 3]], float)
    assert browless_triangles(tint, np.array([[0, 1, 2]])).all()          # all across >= 1
    assert not browless_triangles(tint, np.array([[0, 1, 3]])).any()      # +4 .. -4 crosses the band
    assert not browless_triangles(tint, np.array([[0, 1, 4]])).any()      # a corner in the band
    assert browless_triangles(tint, np.array([[3, 5, 3]])).all()          # all across <= -1
    with OffscreenRenderer(egg, SIZE, samples=4, ctx=gl_ctx) as r:
        camera = r.camera("front")
        split = np.asarray(r.render(view=camera), dtype=int)
        face = r.scene.face
        assert 0 < face.n_browless < face.n_plain == egg.n_triangles
        face.n_browless = 0                     # every triangle through the brow-drawing program
        reference = np.asarray(r.render(view=camera), dtype=int)
    assert np.array_equal(split, reference)
