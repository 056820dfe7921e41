"""The renderer on the default head: framed in every view, openings never show the backdrop,
the irises follow the gaze behind the lids."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image, ImageDraw, ImageFilter

from puppeteer.render.camera import VIEWS, Camera
from puppeteer.render.offscreen import OffscreenRenderer, portrait_points
from puppeteer.render.openings import boundary_loops
from tests.headless import backdrop, foreground, to_image_xy, without_lashes

SIZE = (200, 200)


@pytest.mark.parametrize("view", list(VIEWS))
def test_portrait_frames_the_head_down_to_below_the_chin(renderer, head, view):
    image = renderer.render(view=view)
    mask = foreground(image, backdrop(renderer.ctx, SIZE))
    rows, cols = np.nonzero(mask)
    assert rows.min() > 0 and cols.min() > 0 and cols.max() < SIZE[0] - 1   # crown and sides in
    assert mask[-1].any()                                    # the neck runs out at the bottom
    camera = renderer.camera(view)
    chin = to_image_xy(camera, [head.landmarks["chin"]], SIZE)[0]
    assert 0.7 * SIZE[1] < chin[1] < 0.97 * SIZE[1]          # the chin low in the frame
    assert len(portrait_points(head)) < head.n_vertices      # the neck was left out of the fit


def ordered_loop(triangles: np.ndarray, loop: np.ndarray) -> list[int]:
    """The vertices of one opening in order around it (walking its boundary edges)."""
    edges = np.sort(triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    boundary = unique[(counts == 1) & np.isin(unique[:, 0], loop)]
    neighbours: dict[int, list[int]] = {}
    for a, b in boundary:
        neighbours.setdefault(int(a), []).append(int(b))
        neighbours.setdefault(int(b), []).append(int(a))
    order = [int(loop[0])]
    while len(order) < len(loop):
        step = [n for n in neighbours[order[-1]] if n not in order[-2:]]
        order.append(step[0])
    return order


@pytest.mark.parametrize("view", ["front", "three-quarter"])
def test_openings_never_show_the_backdrop(renderer, head, view):
    """Inside every opening's outline (one pixel in from it) there is head, never backdrop."""
    size = (400, 400)
    with OffscreenRenderer(head, size, ctx=renderer.ctx) as big:
        camera = big.camera(view)
        mask = foreground(big.render(view=camera, gaze=(0.7, -0.3)), backdrop(big.ctx, size))
    seen = 0
    for loop in boundary_loops(head.triangles, head.n_vertices):
        xy = to_image_xy(camera, head.vertices[ordered_loop(head.triangles, loop)], size)
        outline = Image.new("L", size, 0)
        ImageDraw.Draw(outline).polygon([tuple(p) for p in xy], fill=255)
        inside = np.asarray(outline.filter(ImageFilter.MinFilter(3))) > 0
        seen += inside.sum() >= 10
        assert mask[inside].all()
    assert seen >= 2                     # at least the eye openings (the lips are a thin parting)


def test_irises_follow_the_gaze_on_the_default_head(gl_ctx, head):
    size = (160, 80)
    centre = (head.landmarks["eye_right_center"] + head.landmarks["eye_left_center"]) / 2
    camera = Camera(target=centre + [0.0, 0.0, 2.0], distance=30.0, fov_y=12.0, aspect=2.0, radius=20.0)
    with OffscreenRenderer(head, size, ctx=gl_ctx) as r:
        def dark_centroid(gaze):
            img = np.asarray(r.render(view=camera, gaze=gaze), dtype=float)
            eye = to_image_xy(camera, [head.landmarks["eye_left_center"]], size)[0]
            rows, cols = np.mgrid[0: size[1], 0: size[0]]
            near = np.hypot(cols - eye[0], rows - eye[1]) < 9
            luma = img @ [0.299, 0.587, 0.114]
            dark = near & (luma < 0.5 * luma[near].max())
            return np.array([cols[dark].mean(), rows[dark].mean()])
        left, right = dark_centroid((1.0, 0.0)), dark_centroid((-1.0, 0.0))
    assert left[0] - right[0] > 2.0                              # towards +x, image right



def test_the_inner_canthi_show_the_caruncle_not_a_dark_gap(gl_ctx, head):
    """Past the eyeball's nasal edge the opening shows the inside of the head: pink there (the
    caruncle), while the inside seen through the mouth keeps its dark shade.

    Rendered twice, the second time with the caruncle's colour set to the mouth interior's:
    the pixels that differ are where the inside shows through an eye opening. Without the
    eyelashes: in the three-quarter view the far eye's lashes stand in front of its caruncle
    and darken a tenth of it (as they would on a person); what is judged is the inside's shade.
    """
    from puppeteer.render.face_renderer import INTERIOR
    from puppeteer.render.lights import srgb_to_linear
    from puppeteer.render.programs import set_uniforms

    size = (600, 600)
    with OffscreenRenderer(head, size, ctx=gl_ctx) as r:
        without_lashes(r)
        camera = r.camera("three-quarter")
        pink = np.asarray(r.render(view=camera), dtype=int)
        set_uniforms(r.scene.face.interior, u_caruncle=srgb_to_linear(INTERIOR))
        dark = np.asarray(r.render(view=camera), dtype=int)
    changed = np.abs(pink - dark).max(axis=2) > 30
    rows, cols = np.nonzero(changed)
    points = np.column_stack([cols, rows])
    lm = head.landmarks
    for side in ("right", "left"):
        inner = to_image_xy(camera, [lm[f"eye_{side}_inner"]], size)[0]
        near = np.linalg.norm(points - inner, axis=1) < 40
        assert near.sum() > 10, side                       # the inside shows at each inner canthus
        px = pink[rows[near], cols[near]]
        pinkish = (px.max(axis=1) > 110) & (px[:, 0] > px[:, 2] + 30)
        assert pinkish.mean() > 0.9, side                               # pink (edges blend)
        assert np.median(dark[rows[near], cols[near]].max(axis=1)) < 90     # where it was dark
    mouth = to_image_xy(camera, [lm["upper_lip_inner"]], size)[0]
    assert not np.any(np.linalg.norm(points - mouth, axis=1) < 60)   # the mouth stays dark
