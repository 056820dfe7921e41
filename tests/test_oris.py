"""Orbicularis Oris (paper 3.2): the pucker narrows the mouth onto a small opening, pushes the
lips forwards and turns them out, linearly in its level, fading into the skin."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.face.mouth_interior import seam_loop
from puppeteer.face.rig import default_rig
from tests.mouth_support import mouth_of, posed

RIG = default_rig(0)
MOUTH = mouth_of(RIG)
PARAMS = MOUTH.config.oris
RIM, RIM_NU = seam_loop(RIG.mesh, MOUTH.frame)
REST = RIG.mesh.vertices


def nearest(point) -> int:
    return int(np.argmin(np.linalg.norm(REST - point, axis=1)))


def test_pucker_narrows_the_mouth_to_its_configured_width():
    corners = [nearest(RIG.mesh.landmarks[f"mouth_corner_{s}"]) for s in ("right", "left")]
    vertices = RIG.solve({"orbicularis_oris": 1.0})
    rest_width = np.linalg.norm(REST[corners[0]] - REST[corners[1]])
    width = np.linalg.norm(vertices[corners[0]] - vertices[corners[1]])
    assert width / rest_width == pytest.approx(PARAMS.narrow, abs=0.08)
    # the corners come forwards onto the arch as they move in
    assert np.all(vertices[corners, 2] - REST[corners, 2] > 0.5)


def test_lips_protrude_and_open_in_the_middle_only():
    vertices = RIG.solve({"orbicularis_oris": 1.0})
    for name in ("upper_lip_outer", "lower_lip_outer"):
        i = nearest(RIG.mesh.landmarks[name])
        assert vertices[i, 2] - REST[i, 2] > 0.5 * PARAMS.protrude
    upper = RIM[np.argmin(np.abs(RIM_NU - 0.5 * np.pi))]
    lower = RIM[np.argmin(np.abs(RIM_NU - 1.5 * np.pi))]
    gap = vertices[upper, 1] - vertices[lower, 1]
    rest_gap = REST[upper, 1] - REST[lower, 1]
    assert gap - rest_gap > 0.5 * PARAMS.opening[1]        # the small round opening
    near_corner = np.abs(np.sin(RIM_NU)) < 0.3
    side_gap = np.abs(vertices[RIM[near_corner], 1] - MOUTH.frame.seam_y(vertices[RIM[near_corner], 0]))
    assert side_gap.max() < 0.5 * gap                      # closed towards the corners


def test_pucker_is_linear_in_its_level_on_the_control_points():
    _, half = posed(RIG, {"orbicularis_oris": 0.5})
    _, full = posed(RIG, {"orbicularis_oris": 1.0})
    rest = MOUTH.surface.rest_controls
    assert np.abs(full - rest).max() > 0.5
    np.testing.assert_allclose(half - rest, 0.5 * (full - rest), atol=1e-12)


def test_pucker_fades_into_the_skin_and_leaves_the_rest_of_the_face():
    vertices = RIG.solve({"orbicularis_oris": 1.0})
    shift = np.linalg.norm(vertices - REST, axis=1)
    far = np.linalg.norm(REST[:, :2] - MOUTH.frame.centre[:2], axis=1) > 5.0
    assert shift[far].max() == 0.0
    assert np.all(shift[RIG.mesh.region == 11] == 0.0)
