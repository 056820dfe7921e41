"""The lips as a B-spline surface (paper 2.2): fit, carried vertices, smoothness, symmetry.

The default rig's lips: every lip vertex keeps its (u, v) and is evaluated from the 24 x 6
control grid, so the lips are exactly a C2 surface whatever moves the control points, and a lip
vertex moves only when control points do.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from puppeteer.face import bspline
from puppeteer.face.head import build_head
from puppeteer.face.rig import FaceRig, default_rig
from puppeteer.face.mouth import MouthStage
from tests.mouth_support import MOUTH_CONTROLS, mouth_of, posed

RIG = default_rig(0)
MOUTH = mouth_of(RIG)
SURFACE = MOUTH.surface
LIPS = SURFACE.vertices[SURFACE.lips]
levels_strategy = st.fixed_dictionaries({name: st.floats(0.0, 1.0) for name in MOUTH_CONTROLS})


def test_grid_is_the_papers_and_the_fit_is_close():
    assert (SURFACE.nu, SURFACE.nv) == (24, 6) and len(SURFACE.rest_controls) == 144
    error = SURFACE.fit_error[SURFACE.lips]
    assert np.sqrt(np.mean(error ** 2)) < 0.025 and error.max() < 0.06    # cm: rms, worst


def test_the_lips_proper_hold_both_lip_subregions_and_hand_over_to_the_skin():
    lip = RIG.mesh.subregions["upper_lip"] | RIG.mesh.subregions["lower_lip"]
    assert set(np.flatnonzero(lip)) <= set(LIPS.tolist())
    band = SURFACE.weight[~SURFACE.lips]
    assert len(band) > 10 and np.all((band > 0) & (band < 1))


def test_rest_lips_lie_on_the_fitted_surface_and_solve_starts_there():
    np.testing.assert_allclose(RIG.mesh.vertices[LIPS], (SURFACE.basis @ SURFACE.rest_controls)[SURFACE.lips],
                               atol=1e-12)
    np.testing.assert_array_equal(RIG.solve({}), RIG.mesh.vertices)


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(levels=levels_strategy)
def test_lip_vertices_are_the_surface_of_the_posed_controls(levels):
    vertices, controls = posed(RIG, levels)
    np.testing.assert_allclose(vertices[LIPS], (SURFACE.basis @ controls)[SURFACE.lips], atol=1e-9)


@pytest.mark.parametrize("name", ["frontalis_inner_right", "corrugator_supercilii_left", "procerus"])
def test_no_lip_vertex_moves_without_a_control_point_moving(name):
    vertices, controls = posed(RIG, {name: 1.0})
    assert np.abs(vertices - RIG.mesh.vertices).max() > 0.1          # the muscle acts...
    np.testing.assert_array_equal(controls, SURFACE.rest_controls)   # ...not on the lips' controls
    np.testing.assert_array_equal(vertices[LIPS], RIG.mesh.vertices[LIPS])


def test_only_the_surface_moves_the_lips():
    # a lip vertex is skipped by the muscles: its motion is the basis times the controls' motion
    assert not set(LIPS.tolist()) & set(RIG.muscle_stage.pv.tolist())
    vertices, controls = posed(RIG, {"zygomatic_major_left": 1.0, "mentalis": 0.7})
    moved = vertices[LIPS] - RIG.mesh.vertices[LIPS]
    expected = (SURFACE.basis @ (controls - SURFACE.rest_controls))[SURFACE.lips]
    assert np.abs(moved).max() > 0.1
    np.testing.assert_allclose(moved, expected, atol=1e-9)


def _second_derivative_jumps(controls: np.ndarray, samples: int) -> tuple[float, float]:
    """Largest change of S_uu (and of S_vv) between neighbouring samples of a (u, v) grid,
    from second differences of the surface (no analytic derivative involved)."""
    u = np.linspace(0.0, 1.0, samples, endpoint=False)
    v = np.linspace(0.0, 1.0, samples // 4 + 1)
    h_u, h_v = u[1] - u[0], v[1] - v[0]
    uu, vv = np.meshgrid(u, v, indexing="ij")
    s = bspline.evaluate(controls, uu.ravel(), vv.ravel(), 24, 6).reshape(len(u), len(v), 3)
    s_uu = (np.roll(s, -1, 0) - 2 * s + np.roll(s, 1, 0)) / h_u ** 2
    s_vv = (s[:, 2:] - 2 * s[:, 1:-1] + s[:, :-2]) / h_v ** 2
    return (float(np.abs(np.roll(s_uu, -1, 0) - s_uu).max()),
            float(np.abs(np.diff(s_vv, axis=1)).max()))


@settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(levels=levels_strategy)
def test_posed_lip_surface_is_c2_on_a_fine_grid(levels):
    """Second differences of a C2 surface change by O(h) from sample to sample: halving the
    step halves the largest change. Across a crease or a kink (C0 or C1 only) it would not shrink.
    The surface is piecewise cubic, so its second differences are exact: 10 samples per control
    span along u (240 over the 24 spans) already show the halving exactly."""
    _, controls = posed(RIG, levels)
    coarse_u, coarse_v = _second_derivative_jumps(controls, 240)
    fine_u, fine_v = _second_derivative_jumps(controls, 480)
    assert fine_u < 0.62 * coarse_u and fine_v < 0.62 * coarse_v


def test_the_c2_check_fails_across_a_crease():
    # guard for the check above, on a surface with a crease: |x| along u (a kink at 0.5)
    def jumps(samples):
        u = np.linspace(0.0, 1.0, samples, endpoint=False)
        s = np.abs(u - 0.5)
        d2 = (np.roll(s, -1) - 2 * s + np.roll(s, 1)) / (u[1] - u[0]) ** 2
        return np.abs(np.roll(d2, -1) - d2).max()
    assert jumps(480) > 0.62 * jumps(240)


@settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(levels=levels_strategy)
def test_lip_vertex_second_differences_follow_the_surface(levels):
    """Along the seam, second divided differences of the posed lip vertices' displacement stay
    within the displacement surface's own second derivative (no crease between lip vertices)."""
    vertices, controls = posed(RIG, levels)
    seam = np.flatnonzero(SURFACE.seam & SURFACE.lips)
    for upper in (True, False):
        rows = seam[(SURFACE.uv[seam, 0] < 0.5) == upper]
        rows = rows[np.argsort(SURFACE.uv[rows, 0])]
        u, v = SURFACE.uv[rows, 0], SURFACE.uv[rows, 1]
        d = vertices[SURFACE.vertices[rows]] - RIG.mesh.vertices[SURFACE.vertices[rows]]
        divided = 2.0 * (((d[2:] - d[1:-1]) / (u[2:] - u[1:-1])[:, None]
                          - (d[1:-1] - d[:-2]) / (u[1:-1] - u[:-2])[:, None]) / (u[2:] - u[:-2])[:, None])
        fine = np.linspace(u.min(), u.max(), 400)
        delta = controls - SURFACE.rest_controls
        bound = np.abs(bspline.evaluate(delta, fine, np.interp(fine, u, v), 24, 6, du=2)).max()
        assert np.abs(divided).max() <= 1.25 * bound + 1e-6


def test_mirror_symmetric_pose_gives_a_mirror_symmetric_face():
    v = RIG.mesh.vertices
    mirror = cKDTree(v).query(v * [-1, 1, 1])[1]
    assert np.abs(v[mirror] - v * [-1, 1, 1]).max() < 1e-9
    pose = {"orbicularis_oris": 0.6, "jaw_open": 0.7, "zygomatic_major_left": 0.5,
            "zygomatic_major_right": 0.5, "mentalis": 0.4}
    posed_v = RIG.solve(pose)
    assert np.abs(posed_v - v).max() > 1.0
    assert np.abs(posed_v[mirror] - posed_v * [-1, 1, 1]).max() < 1e-9


def test_solves_are_deterministic_and_rebuilt_rigs_agree():
    pose = {"orbicularis_oris": 0.35, "jaw_open": 0.55, "risorius_left": 0.8}
    first = RIG.solve(pose)
    RIG.solve({"jaw_open": 1.0, "mentalis": 1.0})
    np.testing.assert_array_equal(RIG.solve(pose), first)
    raw = build_head(0)
    again = FaceRig(raw, RIG.muscles, [MouthStage(raw)])
    np.testing.assert_array_equal(again.solve(pose), first)
