"""Gaze model (paper 2.3): elliptical range, clamping to its edge, look-at and convergence."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from puppeteer.errors import UserError
from puppeteer.face.eyes import EyeModel, EyeRotation, RotationRange, load_config

RIGHT = np.array([-3.2, 2.5, 7.0])
LEFT = np.array([3.2, 2.5, 7.0])


@pytest.fixture(scope="module")
def eyes() -> EyeModel:
    return EyeModel(RIGHT, LEFT)


def point_along(centre, yaw, pitch, distance=50.0):
    return centre + distance * EyeRotation(yaw, pitch).direction


def test_config_gives_the_documented_range_and_sizes(eyes):
    cfg = eyes.config
    assert cfg.pupil_radius < cfg.iris_radius < cfg.radius
    for side in ("right", "left"):
        r = cfg.ranges[side]
        assert 0 < r.yaw < 90 and 0 < r.up < 90 and 0 < r.down < 90
    assert cfg.default_iris in cfg.irises


def test_rotation_matrix_turns_rest_gaze_onto_direction():
    for yaw, pitch in [(0, 0), (30, 0), (-20, 15), (10, -25)]:
        rot = EyeRotation(yaw, pitch)
        m = rot.matrix
        np.testing.assert_allclose(m @ [0, 0, 1], rot.direction, atol=1e-12)
        np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(m) == pytest.approx(1.0)


def test_gaze_x_plus_one_looks_to_the_subjects_left(eyes):
    pose = eyes.gaze_rotations(1.0, 0.0)
    for side in ("right", "left"):
        assert pose[side].direction[0] > 0.5          # towards +x, the subject's left
        assert pose[side].yaw == pytest.approx(eyes.config.ranges[side].yaw)
    assert eyes.gaze_rotations(-1.0, 0.0).right.direction[0] < -0.5


def test_gaze_y_up_and_down_reach_their_own_half_axes(eyes):
    r = eyes.config.ranges["right"]
    assert eyes.gaze_rotations(0.0, 1.0).right.pitch == pytest.approx(r.up)
    assert eyes.gaze_rotations(0.0, -1.0).right.pitch == pytest.approx(-r.down)
    assert eyes.gaze_rotations(0.0, 1.0).right.direction[1] > 0


@given(st.floats(-1, 1), st.floats(-1, 1))
@settings(max_examples=200, deadline=None)
def test_controls_map_inside_the_ellipse_and_corners_onto_its_edge(gx, gy):
    eyes = EyeModel(RIGHT, LEFT)
    rot = eyes.gaze_rotations(gx, gy).right
    r = eyes.config.ranges["right"]
    assert r.extent(rot.yaw, rot.pitch) <= 1.0 + 1e-12
    # Same quadrant as the controls: the mapping never flips a direction.
    assert rot.yaw * gx >= 0 and rot.pitch * gy >= 0
    corner = eyes.gaze_rotations(math.copysign(1.0, gx or 1.0), math.copysign(1.0, gy or 1.0)).right
    assert r.extent(corner.yaw, corner.pitch) == pytest.approx(1.0)


def test_junk_controls_are_clipped_not_raised(eyes):
    far = eyes.gaze_rotations(7.0, -3.0)
    assert far == eyes.gaze_rotations(1.0, -1.0)
    assert eyes.gaze_rotations(float("nan"), 0.0) == eyes.gaze_rotations(0.0, 0.0)


def test_inside_targets_are_hit_exactly(eyes):
    r = eyes.config.ranges["left"]
    for yaw, pitch in [(0, 0), (0.5 * r.yaw, 0.3 * r.up), (-0.7 * r.yaw, -0.5 * r.down), (0, 0.99 * r.up)]:
        target = point_along(LEFT, yaw, pitch)
        rot = eyes.look_at(target).left
        assert rot.yaw == pytest.approx(yaw, abs=1e-9) and rot.pitch == pytest.approx(pitch, abs=1e-9)
        to_target = (target - LEFT) / np.linalg.norm(target - LEFT)
        np.testing.assert_allclose(rot.direction, to_target, atol=1e-12)


@given(st.floats(-179, 179), st.floats(-89, 89))
@settings(max_examples=200, deadline=None)
def test_outside_targets_clamp_to_the_edge_keeping_the_angle(yaw, pitch):
    eyes = EyeModel(RIGHT, LEFT)
    r = eyes.config.ranges["right"]
    target = point_along(RIGHT, yaw, pitch)
    rot = eyes.look_at(target).right
    # Angles of the target seen from the eye (atan2 may move yaw past 90 to the far side).
    d = target - RIGHT
    t_yaw = math.degrees(math.atan2(d[0], d[2]))
    t_pitch = math.degrees(math.atan2(d[1], math.hypot(d[0], d[2])))
    if r.extent(t_yaw, t_pitch) <= 1.0:
        assert (rot.yaw, rot.pitch) == pytest.approx((t_yaw, t_pitch), abs=1e-9)
        return
    assert r.extent(rot.yaw, rot.pitch) == pytest.approx(1.0, abs=1e-12)     # on the edge
    assert r.extent(rot.yaw, rot.pitch) <= 1.0 + 1e-12                       # never past it
    assert math.atan2(rot.pitch / r.pitch_axis(rot.pitch), rot.yaw / r.yaw) == pytest.approx(
        math.atan2(t_pitch / r.pitch_axis(t_pitch), t_yaw / r.yaw), abs=1e-9)
    assert math.atan2(rot.pitch, rot.yaw) == pytest.approx(math.atan2(t_pitch, t_yaw), abs=1e-9)


def test_far_to_the_side_ends_exactly_at_the_yaw_limit(eyes):
    rot = eyes.look_at(RIGHT + [100.0, 0.0, 1.0]).right
    assert rot.yaw == pytest.approx(eyes.config.ranges["right"].yaw)
    assert rot.pitch == pytest.approx(0.0)
    behind = eyes.look_at(RIGHT + [-5.0, 0.0, -50.0]).right
    assert behind.yaw == pytest.approx(-eyes.config.ranges["right"].yaw)


def test_near_targets_converge_far_ones_are_parallel(eyes):
    near = eyes.look_at([0.0, 2.5, 25.0])
    assert near.right.yaw > 0 > near.left.yaw               # both turn towards the nose
    assert near.right.yaw == pytest.approx(-near.left.yaw)  # symmetric target, symmetric eyes
    nearer = eyes.look_at([0.0, 2.5, 15.0])
    assert nearer.right.yaw - nearer.left.yaw > near.right.yaw - near.left.yaw
    far = eyes.look_at([0.0, 2.5, 1e7])
    assert far.right.yaw - far.left.yaw == pytest.approx(0.0, abs=1e-4)


def test_pose_chooses_target_over_controls(eyes):
    assert eyes.pose(0.3, 0.2) == eyes.gaze_rotations(0.3, 0.2)
    assert eyes.pose(0.3, 0.2, target=[0, 0, 30]) == eyes.look_at([0, 0, 30])


def test_range_clamp_is_radial_in_angle_space():
    r = RotationRange(yaw=30.0, up=20.0, down=25.0)
    assert r.clamp(10.0, 5.0) == (10.0, 5.0)
    yaw, pitch = r.clamp(60.0, 0.0)
    assert (yaw, pitch) == pytest.approx((30.0, 0.0))
    yaw, pitch = r.clamp(0.0, -80.0)
    assert (yaw, pitch) == pytest.approx((0.0, -25.0))


def test_per_eye_range_override_and_bad_config(tmp_path):
    path = tmp_path / "eyes.toml"
    base = (
        '[eyeball]\nradius = 1.2\niris_radius = 0.6\npupil_radius = 0.2\n'
        '[range]\nyaw = 35.0\nup = 25.0\ndown = 30.0\n'
        '[iris]\ndefault = "blue"\n[iris.colours.blue]\n'
        'pupil_side = [0.5, 0.5, 0.5]\nouter = [0.3, 0.5, 0.7]\nlimbus = [0.1, 0.1, 0.2]\n')
    path.write_text(base + '[range.left]\nyaw = 20.0\n')
    cfg = load_config(path)
    assert cfg.ranges["left"].yaw == 20.0 and cfg.ranges["right"].yaw == 35.0
    assert cfg.ranges["left"].up == 25.0
    path.write_text(base.replace("up = 25.0", "up = -5"))
    with pytest.raises(UserError, match="up"):
        load_config(path)
    path.write_text(base.replace('default = "blue"', 'default = "violet"'))
    with pytest.raises(UserError, match="violet"):
        load_config(path)
    with pytest.raises(UserError, match="hazel"):
        load_config().iris("purple")


def test_mesh_without_eye_landmarks_is_a_user_error():
    class NoEyes:
        landmarks = {"nose_tip": np.zeros(3)}
    with pytest.raises(UserError, match="eye_right_center"):
        EyeModel.from_mesh(NoEyes())
