"""The eyelids on the default head: closing, wink, levator, squeeze, gaze, eyeball, symmetry."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.spatial import cKDTree

from eyelid_support import SIDES, gap, margin_pairs, signed_opening
from puppeteer.face.eyes import EyeModel
from puppeteer.face.mesh import REGION_NUMBER
from puppeteer.face.rig import default_rig

PALP = "orbicularis_oculi_palpebralis_{}"
LEVATOR = "levator_palpebrae_superioris_{}"
ORBIT = "orbicularis_oculi_orbitalis_{}"


@pytest.fixture(scope="module")
def rig():
    return default_rig(0)


@pytest.fixture(scope="module")
def pairs(rig):
    return {side: margin_pairs(rig.mesh, side) for side in SIDES}


def centre(rig, side):
    return rig.mesh.landmarks[f"eye_{side}_center"]


def opening(rig, v, pairs, side):
    """Vertical opening (cm) at the widest pair."""
    up, lo = pairs[side]
    return float((v[up, 1] - v[lo, 1]).max())


@pytest.mark.parametrize("side", SIDES)
def test_each_eye_closes_fully_at_1_and_alone(rig, pairs, side):
    other = SIDES[1 - SIDES.index(side)]
    rest = rig.mesh.vertices
    assert gap(rest, pairs[side]) > 0.8                          # open at rest
    v = rig.solve({PALP.format(side): 1.0})
    assert gap(v, pairs[side]) < 1e-9                             # margins meet exactly
    assert gap(v, pairs[other]) == pytest.approx(gap(rest, pairs[other]))
    half = rig.solve({PALP.format(side): 0.5})
    assert 0.2 * gap(rest, pairs[side]) < gap(half, pairs[side]) < 0.8 * gap(rest, pairs[side])


def test_level_0_is_the_rest_face(rig):
    zero = {name: 0.0 for name in rig.controls}
    np.testing.assert_array_equal(rig.solve(zero), rig.mesh.vertices)


def test_the_upper_lid_does_most_of_the_travel(rig, pairs):
    v = rig.solve({"blink": 1.0})
    for side in SIDES:
        up, lo = pairs[side]
        rest = rig.mesh.vertices
        down = rest[up, 1] - v[up, 1]
        rise = v[lo, 1] - rest[lo, 1]
        assert np.all(down >= -1e-12) and np.all(rise >= -1e-12)
        assert down.max() > 2.0 * rise.max() > 0.0


def test_closing_is_exact_at_any_gaze_levator_and_squeeze(rig, pairs):
    for gx, gy, lev, sq in itertools.product((-1.0, 0.0, 1.0), (-1.0, 1.0), (0.0, 1.0), (0.0, 0.4)):
        v = rig.solve({"blink": 1.0, "gaze_x": gx, "gaze_y": gy, LEVATOR.format("right"): lev,
                       ORBIT.format("left"): sq})
        for side in SIDES:
            assert gap(v, pairs[side]) < 1e-9, (gx, gy, lev, sq, side)


@pytest.mark.parametrize("scheme, dc", [("sequential", 0.2), ("parallel", 0.05), ("parallel", 1.0)])
def test_closing_is_exact_whatever_the_scheme_and_step(rig, pairs, scheme, dc):
    v = rig.solve({"blink": 1.0, "gaze_y": -0.7, LEVATOR.format("left"): 0.6, ORBIT.format("right"): 0.3},
                  scheme, dc=dc)
    assert max(gap(v, pairs[s]) for s in SIDES) < 1e-9


def test_no_lid_vertex_inside_the_eyeball_and_no_overlap(rig, pairs):
    eyes = EyeModel.from_mesh(rig.mesh)
    lid = np.isin(rig.mesh.region, [REGION_NUMBER[f"{s}_{p}_eyelid"] for s in SIDES for p in ("upper", "lower")])
    worst, tightest = np.inf, np.inf
    for close, lev, sq, gx, gy in itertools.product((0.0, 0.35, 0.7, 1.0), (0.0, 1.0), (0.0, 0.5, 1.0),
                                                     (-1.0, 0.0, 1.0), (-1.0, 0.0, 1.0)):
        levels = {PALP.format("right"): close, PALP.format("left"): close * 0.5, LEVATOR.format("right"): lev,
                  ORBIT.format("right"): sq, ORBIT.format("left"): sq, "gaze_x": gx, "gaze_y": gy}
        v = rig.solve(levels)
        for side in SIDES:
            d = np.linalg.norm(v[lid] - centre(rig, side), axis=1)
            worst = min(worst, float(d.min()))
            tightest = min(tightest, float(signed_opening(v, pairs[side], centre(rig, side)).min()))
    assert worst >= eyes.radius
    assert tightest >= -1e-9                                      # upper never below lower


def test_levator_raises_the_upper_margin_only(rig, pairs):
    rest = rig.mesh.vertices
    v = rig.solve({LEVATOR.format("right"): 1.0})
    up, lo = pairs["right"]
    assert (v[up, 1] - rest[up, 1]).max() > 0.15
    assert np.all(v[up, 1] - rest[up, 1] >= -1e-12)
    np.testing.assert_allclose(v[lo], rest[lo], atol=1e-12)
    assert opening(rig, v, pairs, "right") > opening(rig, rest, pairs, "right") + 0.15


def test_orbitalis_raises_the_cheek_and_narrows_the_opening(rig, pairs):
    rest = rig.mesh.vertices
    eye = centre(rig, "right")
    cheek = ((rig.mesh.region == REGION_NUMBER["right_middle_face"]) & (rest[:, 1] < eye[1] - 1.2)
             & (np.abs(rest[:, 0] - eye[0]) < 1.0))
    v = rig.solve({ORBIT.format("right"): 0.35})
    rise = v[cheek, 1] - rest[cheek, 1]
    assert rise.max() > 0.08 and rise.min() > -1e-9
    assert (v[cheek, 2] - rest[cheek, 2]).max() > 0.02           # bunched forward
    assert opening(rig, v, pairs, "right") < 0.5 * opening(rig, rest, pairs, "right")
    # beyond the coupled closing (2 x 0.35), the squeeze itself lifts the lower lid (the left eye
    # closes as well in both, so that closing the right one is not a wink, which would squeeze it)
    squeezed = rig.solve({ORBIT.format("right"): 0.35, PALP.format("left"): 0.7})
    closing_only = rig.solve({PALP.format("right"): 0.7, PALP.format("left"): 0.7})
    _, lo = pairs["right"]
    assert (squeezed[lo, 1] - closing_only[lo, 1]).max() > 0.03
    # and it pulls the brow down a little
    brow = int(cKDTree(rest).query(rig.mesh.landmarks["brow_right_inner"] + [-1.2, -0.3, 0.0])[1])
    assert v[brow, 1] < rest[brow, 1]


def test_the_lids_follow_the_gaze_up_and_down(rig, pairs):
    rest = rig.mesh.vertices
    up, lo = pairs["right"]
    down = rig.solve({"gaze_y": -1.0})
    upward = rig.solve({"gaze_y": 1.0})
    assert (rest[up, 1] - down[up, 1]).max() > 0.1         # upper lid comes down with the eye
    assert (upward[up, 1] - rest[up, 1]).max() > 0.05
    assert 0.0 < (rest[lo, 1] - down[lo, 1]).max() < (rest[up, 1] - down[up, 1]).max()
    sideways = rig.solve({"gaze_x": 1.0})
    np.testing.assert_array_equal(sideways, rest)           # no pitch, no lid motion


@pytest.mark.parametrize("base", ["orbicularis_oculi_palpebralis", "levator_palpebrae_superioris",
                                  "orbicularis_oculi_orbitalis"])
def test_left_mirrors_right(rig, base):
    v = rig.mesh.vertices
    mirror = cKDTree(v).query(v * [-1, 1, 1])[1]
    right = rig.solve({f"{base}_right": 0.7, "gaze_x": 0.6, "gaze_y": -0.5})
    left = rig.solve({f"{base}_left": 0.7, "gaze_x": -0.6, "gaze_y": -0.5})
    assert np.abs(left[mirror] - right * [-1, 1, 1]).max() < 1e-9


def test_same_levels_same_face_whatever_came_before(rig):
    levels = {PALP.format("right"): 0.6, ORBIT.format("left"): 0.3, "gaze_y": 0.4, "blink": 0.2}
    first = rig.solve(levels)
    rig.solve({"blink": 1.0, "gaze_x": -1.0, LEVATOR.format("left"): 0.9})
    np.testing.assert_array_equal(rig.solve(levels), first)


def test_the_rest_of_the_head_and_the_mouth_never_move(rig):
    v = rig.solve({"blink": 1.0, ORBIT.format("right"): 1.0, ORBIT.format("left"): 1.0,
                   LEVATOR.format("right"): 1.0, "gaze_y": -1.0})
    moved = np.linalg.norm(v - rig.mesh.vertices, axis=1) > 0
    still = np.isin(rig.mesh.region, [REGION_NUMBER[n] for n in ("rest_of_head", "right_lower_face",
                                                                  "left_lower_face")])
    assert moved.sum() > 200 and not np.any(moved & still)


def test_stage_stays_within_its_motion_bound(rig):
    stage = rig.stages[-1]
    rng = np.random.default_rng(7)
    bound = stage.motion_bound()
    for _ in range(12):
        levels = np.zeros(len(rig.controls))
        block = slice(len(rig.controls) - len(stage.names), None)
        levels[block] = rng.uniform(stage.low, stage.high)
        d = np.linalg.norm(rig.solve(levels) - rig.mesh.vertices, axis=1)
        assert np.all(d <= bound + 1e-9)
