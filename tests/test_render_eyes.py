"""Eyeballs as drawn: the iris follows the gaze, sits behind the lids, colour and highlight."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.render.camera import Camera
from puppeteer.render.offscreen import OffscreenRenderer
from puppeteer.render.openings import boundary_loops
from tests.headless import to_image_xy, without_lashes

SIZE = (120, 120)


@pytest.fixture(scope="module")
def closeup(gl_ctx, egg):
    """The egg's eyes without their lashes (render/lashes.py): the irises are found as the dark
    pixels inside the eyeball's disc, and the lashes' strands in front of it are dark too."""
    r = OffscreenRenderer(egg, SIZE, ctx=gl_ctx)
    without_lashes(r)
    yield r
    r.release()


def eye_camera(egg, side="left"):
    centre = egg.landmarks[f"eye_{side}_center"]
    return Camera(target=centre + [0.0, 0.0, 1.0], distance=14.0, fov_y=14.0, radius=15.0)


def iris_centroid(renderer, egg, gaze, side="left"):
    """Column and row of the iris and pupil: dark pixels inside the eyeball's projected disc."""
    camera = eye_camera(egg, side)
    image = np.asarray(renderer.render(view=camera, gaze=gaze), dtype=float)
    centre = egg.landmarks[f"eye_{side}_center"]
    c = to_image_xy(camera, [centre], SIZE)[0]
    rim = to_image_xy(camera, [centre + [renderer.scene.eyes.radius, 0.0, 0.0]], SIZE)[0]
    radius = np.linalg.norm(rim - c)
    rows, cols = np.mgrid[0: SIZE[1], 0: SIZE[0]]
    disc = np.hypot(cols - c[0], rows - c[1]) < 0.9 * radius
    luma = image @ [0.299, 0.587, 0.114]
    dark = disc & (luma < 0.45 * np.percentile(luma[disc], 95))
    assert dark.sum() > 10
    return np.array([cols[dark].mean(), rows[dark].mean()]), radius, image


def test_iris_moves_with_gaze_left_right(closeup, egg):
    left, radius, _ = iris_centroid(closeup, egg, (1.0, 0.0))
    right, _, _ = iris_centroid(closeup, egg, (-1.0, 0.0))
    # gaze_x = +1 turns to the subject's left, +x, which is image right in this frontal view.
    assert left[0] - right[0] > 0.5 * radius
    assert abs(left[1] - right[1]) < 0.15 * radius


def test_iris_moves_with_gaze_up_down(closeup, egg):
    up, radius, _ = iris_centroid(closeup, egg, (0.0, 1.0))
    down, _, _ = iris_centroid(closeup, egg, (0.0, -1.0))
    assert down[1] - up[1] > 0.3 * radius           # image rows grow downwards


def test_look_at_converges_both_irises(gl_ctx, egg):
    with OffscreenRenderer(egg, SIZE, ctx=gl_ctx) as r:
        without_lashes(r)
        near = np.array([0.0, 2.5, 20.0])
        left, _, _ = iris_centroid(r, egg, (0.0, 0.0), "left")
        r_left, radius, _ = iris_centroid(r, egg, r.pose(look_at=near), "left")
        r_right, _, _ = iris_centroid(r, egg, r.pose(look_at=near), "right")
        right, _, _ = iris_centroid(r, egg, (0.0, 0.0), "right")
    assert left[0] - r_left[0] > 0.15 * radius       # the left eye turns towards the nose (-x)
    assert r_right[0] - right[0] > 0.15 * radius     # and the right eye towards +x


def test_eyeballs_stay_behind_the_skin(closeup, egg):
    camera = eye_camera(egg)
    a = np.asarray(closeup.render(view=camera, gaze=(1.0, 0.0)), dtype=int)
    b = np.asarray(closeup.render(view=camera, gaze=(-1.0, 0.4)), dtype=int)
    changed = np.abs(a - b).max(axis=2) > 2
    rows, cols = np.nonzero(changed)
    # The eye opening: the mesh's boundary loop nearest the eye centre.
    centre = egg.landmarks["eye_left_center"]
    loop = min(boundary_loops(egg.triangles, egg.n_vertices),
               key=lambda lp: np.linalg.norm(egg.vertices[lp].mean(axis=0) - centre))
    xy = to_image_xy(camera, egg.vertices[loop], SIZE)
    assert changed.any()
    assert cols.min() >= xy[:, 0].min() - 2 and cols.max() <= xy[:, 0].max() + 2
    assert rows.min() >= xy[:, 1].min() - 2 and rows.max() <= xy[:, 1].max() + 2


def test_iris_colour_comes_from_the_config(gl_ctx, egg):
    colours = {}
    for name in ("blue", "brown"):
        with OffscreenRenderer(egg, SIZE, iris=name, ctx=gl_ctx) as r:
            centre, radius, image = iris_centroid(r, egg, (0.0, 0.0))
            c = centre.round().astype(int)
            ring = image[c[1] - 3: c[1] + 4, c[0] + 4: c[0] + 7].reshape(-1, 3)  # iris, off the pupil
            colours[name] = ring.mean(axis=0)
    assert colours["blue"][2] / colours["blue"][0] > 1.2 * colours["brown"][2] / colours["brown"][0]


def test_cornea_has_a_sharp_highlight(closeup, egg):
    centre, radius, image = iris_centroid(closeup, egg, (0.0, 0.0))
    rows, cols = np.mgrid[0: SIZE[1], 0: SIZE[0]]
    iris = np.hypot(cols - centre[0], rows - centre[1]) < 0.4 * radius
    luma = image[iris] @ [0.299, 0.587, 0.114]
    assert luma.max() > 200                           # a near-white glint of the key light
    assert (luma > 200).mean() < 0.08                 # and a small one
