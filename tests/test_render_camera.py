"""Camera presets frame any mesh's bounds; orbit and zoom stay within their limits."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.render.camera import VIEWS, Camera
from tests.headless import egg_head


@pytest.fixture(scope="module")
def points():
    return egg_head(rings=16, segments=24).vertices


@pytest.mark.parametrize("view", list(VIEWS))
@pytest.mark.parametrize("aspect", [1.0, 16 / 9, 0.6])
def test_presets_frame_the_bounds_with_a_margin(points, view, aspect):
    size = (round(400 * aspect), 400)
    cam = Camera.preset(view, points, aspect=size[0] / size[1], margin=1.1)
    px = cam.project(points, size)
    assert np.all(px[:, 2] > 0)                                  # all in front of the camera
    lo, hi = px[:, :2].min(axis=0), px[:, :2].max(axis=0)
    assert np.all(lo >= 0) and np.all(hi <= size)               # nothing outside the image
    # Tight: some vertex touches the frame less the margin, none goes past it.
    ndc = np.abs(px[:, :2] / np.asarray(size) * 2.0 - 1.0)
    assert ndc.max() == pytest.approx(1 / 1.1, abs=1e-9)
    centre = (lo + hi) / 2 / np.asarray(size)
    np.testing.assert_allclose(centre, [0.5, 0.5], atol=0.08)
    # The bounding box's centre is on the optical axis.
    box_centre = cam.project([(points.min(0) + points.max(0)) / 2], size)[0, :2]
    np.testing.assert_allclose(box_centre, np.asarray(size) / 2, atol=1e-6)


def test_presets_follow_the_mesh_wherever_it_is(points):
    moved = points * 2.0 + [30.0, -12.0, 5.0]
    a = Camera.preset("front", points)
    b = Camera.preset("front", moved)
    np.testing.assert_allclose(b.target, a.target * 2.0 + [30.0, -12.0, 5.0])
    assert b.distance == pytest.approx(2.0 * a.distance)


def test_view_directions(points):
    front = Camera.preset("front", points)
    _, _, back = front.axes()
    np.testing.assert_allclose(back, [0, 0, 1], atol=1e-12)      # on +z, looking along -z
    assert front.position[2] > front.target[2]
    three = Camera.preset("three-quarter", points)
    angle = np.degrees(np.arctan2(three.axes()[2][0], three.axes()[2][2]))
    assert 35.0 <= angle <= 40.0                                 # towards the subject's left
    side = Camera.preset("side", points)
    np.testing.assert_allclose(side.axes()[2], [1, 0, 0], atol=1e-12)


def test_front_view_maps_subject_left_to_image_right(points):
    cam = Camera.preset("front", points)
    px = cam.project(np.array([[5.0, 0, 5], [-5.0, 0, 5], [0, 5.0, 5]]), (400, 400))
    assert px[0, 0] > 200 > px[1, 0]
    assert px[2, 1] > 200                                       # +y is up (GL origin bottom-left)


def test_unknown_view_names_the_choices(points):
    with pytest.raises(UserError, match="three-quarter"):
        Camera.preset("frontal", points)


def test_orbit_and_zoom_limits(points):
    cam = Camera.preset("front", points)
    cam.orbit(30.0, 100.0)
    assert cam.azimuth == pytest.approx(30.0) and cam.elevation == pytest.approx(85.0)
    cam.orbit(340.0, -300.0)
    assert cam.azimuth == pytest.approx(10.0) and cam.elevation == pytest.approx(-85.0)
    for _ in range(50):
        cam.zoom(2.0)
    assert cam.distance == pytest.approx(1.2 * cam.radius)
    cam.zoom(0.0)                                               # junk factor: ignored
    assert cam.distance == pytest.approx(1.2 * cam.radius)
    for _ in range(50):
        cam.zoom(0.5)
    assert cam.distance == pytest.approx(20.0 * cam.radius)
    near, far = cam.near_far()
    assert 0 < near < cam.distance - cam.radius and far > cam.distance + cam.radius


def test_view_matrix_is_rigid_and_puts_target_on_axis(points):
    cam = Camera.preset("three-quarter", points, elevation=12.0)
    v = cam.view_matrix()
    np.testing.assert_allclose(v[:3, :3] @ v[:3, :3].T, np.eye(3), atol=1e-12)
    t = v @ np.r_[cam.target, 1.0]
    np.testing.assert_allclose(t[:2], [0, 0], atol=1e-9)
    assert t[2] == pytest.approx(-cam.distance)
