"""The jaw (paper 3.4): angle, the one-third corners, the upper lip pulled down at its corners,
the lower teeth following, and a lower face that turns without tearing or folding."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from puppeteer.face.geometry import face_normals
from puppeteer.face.jaw import lip_share
from puppeteer.face.mouth_interior import MouthInterior, seam_loop
from puppeteer.face.head import build_head
from puppeteer.face.mouth import MouthStage
from puppeteer.face.mouth_config import default_config
from puppeteer.face.rig import FaceRig, default_rig
from tests.mouth_support import angle_about, mouth_of, posed

RIG = default_rig(0)
# the paper's jaw is a pure rotation; ours also glides forwards (tested apart): the rules of 3.4
# are checked on a rig without the glide, where a turn about the axis is all there is
_RAW = build_head(0)
_CONFIG = default_config()
TURN = FaceRig(_RAW, RIG.muscles, [MouthStage(_RAW, replace(_CONFIG, jaw=replace(_CONFIG.jaw, glide=0.0)))])
MOUTH = mouth_of(TURN)
JAW = MOUTH.jaw
CORNER = JAW.params.corner_share
RIM, RIM_NU = seam_loop(RIG.mesh, MOUTH.frame)


def rim_shares(level: float) -> np.ndarray:
    """Each seam vertex's turn about the pivot axis as a share of the jaw's angle."""
    vertices = TURN.solve({"jaw_open": level})
    turned = angle_about(JAW.pivot, vertices[RIM]) - angle_about(JAW.pivot, TURN.mesh.vertices[RIM])
    return turned / (level * JAW.max_angle)


def test_the_rule_itself():
    nu = np.linspace(0.0, 2 * np.pi, 721)
    f = lip_share(nu, CORNER)
    assert lip_share(np.array([1.5 * np.pi]), CORNER)[0] == pytest.approx(1.0)
    assert lip_share(np.array([0.0, np.pi]), CORNER) == pytest.approx([CORNER, CORNER])
    assert lip_share(np.array([0.5 * np.pi]), CORNER)[0] == pytest.approx(0.0)
    step = np.diff(f)                       # smooth round the mouth: no jump in the slope either
    assert np.abs(np.diff(step)).max() < 1e-3


def test_jaw_open_maps_to_the_configured_angle():
    vertices, controls = posed(TURN, {"jaw_open": 1.0})
    lower_middle = np.argmin(np.abs(MOUTH.surface.control_uv[:, 0] - 0.75) + np.abs(MOUTH.surface.control_uv[:, 1] - 1 / 3))
    rest = MOUTH.surface.rest_controls[lower_middle:lower_middle + 1]
    turned = angle_about(JAW.pivot, controls[lower_middle:lower_middle + 1]) - angle_about(JAW.pivot, rest)
    assert turned[0] == pytest.approx(JAW.max_angle, rel=1e-6)     # a control point: the rule exactly
    m = TURN.rigid({"jaw_open": 0.4})["jaw"]
    assert np.arctan2(m[2, 1], m[1, 1]) == pytest.approx(0.4 * JAW.max_angle)
    np.testing.assert_allclose(m @ np.r_[JAW.pivot, 1.0], np.r_[JAW.pivot, 1.0], atol=1e-12)  # about the axis
    np.testing.assert_array_equal(RIG.rigid({})["jaw"], np.eye(4))


def test_the_glide_moves_the_jaw_forwards_as_it_opens():
    glide = mouth_of(RIG).jaw.params.glide
    assert glide > 0
    with_glide, without = RIG.rigid({"jaw_open": 1.0})["jaw"], TURN.rigid({"jaw_open": 1.0})["jaw"]
    np.testing.assert_allclose(with_glide[:3, 3] - without[:3, 3], [0.0, 0.0, glide], atol=1e-12)
    chin = np.argmin(np.linalg.norm(RIG.mesh.vertices - RIG.mesh.landmarks["chin"], axis=1))
    forward = RIG.solve({"jaw_open": 1.0})[chin, 2] - TURN.solve({"jaw_open": 1.0})[chin, 2]
    assert forward == pytest.approx(glide, rel=0.1)


@pytest.mark.parametrize("level", [0.5, 1.0])
def test_lower_lip_middle_turns_fully_and_the_corners_by_a_third(level):
    shares = rim_shares(level)
    lower_middle = np.argmin(np.abs(RIM_NU - 1.5 * np.pi))
    corners = [np.argmin(np.abs(np.angle(np.exp(1j * (RIM_NU - c))))) for c in (0.0, np.pi)]
    assert shares[lower_middle] == pytest.approx(1.0, abs=0.03)
    for c in corners:
        assert shares[c] == pytest.approx(CORNER, abs=0.04)
    # in between the share falls smoothly from the middle to each corner
    lower = np.flatnonzero(RIM_NU > np.pi)
    lower = lower[np.argsort(RIM_NU[lower])]
    s = shares[lower]
    peak = int(np.argmax(s))
    assert np.all(np.diff(s[:peak + 1]) > -1e-3) and np.all(np.diff(s[peak:]) < 1e-3)


def test_upper_lip_is_pulled_down_towards_its_corners_not_in_its_middle():
    shares = rim_shares(1.0)
    vertices = TURN.solve({"jaw_open": 1.0})
    upper = np.flatnonzero((RIM_NU > 0.05) & (RIM_NU < np.pi - 0.05))
    upper = upper[np.argsort(RIM_NU[upper])]
    middle = upper[np.argmin(np.abs(RIM_NU[upper] - 0.5 * np.pi))]
    assert abs(shares[middle]) < 0.03
    assert TURN.mesh.vertices[RIM[middle], 1] - vertices[RIM[middle], 1] < 0.1      # cm
    half = upper[RIM_NU[upper] < 0.5 * np.pi]          # right corner to the middle
    assert np.all(np.diff(shares[half]) < 1e-3)        # less and less towards the middle
    drop = TURN.mesh.vertices[RIM[half], 1] - vertices[RIM[half], 1]
    assert drop[0] > 1.0 and drop[0] > 10 * drop[-1]


def test_lower_teeth_follow_the_jaw_behind_the_lower_lip():
    interior = MouthInterior(RIG.mesh)
    lower = interior.lower_teeth.positions
    incisors = np.flatnonzero(np.abs(lower[:, 0]) < 0.6)
    edge = np.r_[lower[incisors[np.argmax(lower[incisors, 1])]], 1.0]   # a lower incisor's edge
    lip_vertex = RIM[np.argmin(np.abs(RIM_NU - 1.5 * np.pi))]
    rest_lip = RIG.mesh.vertices[lip_vertex]
    for level in (0.5, 1.0):
        moved = (RIG.rigid({"jaw_open": level})["jaw"] @ edge)[:3]
        lip = RIG.solve({"jaw_open": level})[lip_vertex]
        assert moved[2] < lip[2] - 0.3                     # still behind the lower lip
        # both go down together; the lip, further from the pivot, a little more
        assert 0.7 < (edge[1] - moved[1]) / (rest_lip[1] - lip[1]) <= 1.0


def test_the_face_turns_without_folding_and_the_far_neck_stays():
    rest, tri = RIG.mesh.vertices, RIG.mesh.triangles
    for level in (0.5, 1.0):
        vertices = RIG.solve({"jaw_open": level})
        n0, n1 = face_normals(rest, tri), face_normals(vertices, tri)
        cos = np.einsum("ij,ij->i", n0, n1) / np.linalg.norm(n0, axis=1) / np.linalg.norm(n1, axis=1)
        assert cos.min() > 0.0, "a triangle folded over"
        low_neck = rest[:, 1] < -15.0
        assert low_neck.any() and np.abs(vertices[low_neck] - rest[low_neck]).max() < 0.05
        behind = rest[:, 2] < JAW.pivot[2] - 0.5
        assert np.abs(vertices[behind] - rest[behind]).max() == 0.0


def test_jaw_motion_stays_within_its_bound():
    bound = mouth_of(RIG).motion_bound()[:RIG.mesh.n_vertices]
    shift = np.linalg.norm(RIG.solve({"jaw_open": 1.0}) - RIG.mesh.vertices, axis=1)
    free = np.isfinite(bound)
    assert np.all(shift[free] <= bound[free] + 1e-9)
