"""FaceRig's inputs: levels by state, by name or as an array, validated; the step schedule."""

from __future__ import annotations

import math

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.face import reference
from puppeteer.face.controls import Control, ControlSpace, FaceState
from puppeteer.face.rig import FaceRig
from puppeteer.face.solver import check_combine, schedule

MESH = reference.synthetic_face()
MUSCLES = reference.random_muscles(np.random.default_rng(2), MESH, 3)
RIG = FaceRig(MESH, MUSCLES)


@pytest.mark.parametrize("levels", [{"muscle_0": 1.5}, {"muscle_1": -0.1}, [0.2, 1.01, 0.0], [0.0, 0.0, -1.0]])
def test_levels_outside_0_1_are_user_errors(levels):
    with pytest.raises(UserError) as info:
        RIG.solve(levels)
    message = str(info.value)
    assert "outside [0, 1]" in message and "muscle_" in message and "\n" not in message


@pytest.mark.parametrize("levels, words", [
    ({"muscle_9": 0.5}, "unknown control 'muscle_9'"),
    ({"muscle_0": float("nan")}, "is not a number"),
    ({"muscle_0": "0.5"}, "is not a number"),
    ({"muscle_0": True}, "is not a number"),
    ([0.5, 0.5], "expected 3 levels"),
    ([0.5, float("nan"), 0.0], "level nan for muscle_1 is not a number"),
])
def test_bad_levels(levels, words):
    with pytest.raises(UserError) as info:
        RIG.solve(levels)
    assert words in str(info.value)


def test_unknown_name_lists_the_choices():
    with pytest.raises(UserError) as info:
        RIG.solve({"musle_1": 0.5})
    assert "did you mean muscle_1" in str(info.value) and "muscle_2" in str(info.value)


@pytest.mark.parametrize("scheme, dc, words", [
    ("paralel", 0.2, "unknown combination scheme 'paralel'"),
    ("parallel", 0.0, "step dc 0.0 must be a number greater than 0"),
    ("parallel", -1.0, "must be a number greater than 0"),
    ("sum", float("nan"), "must be a number greater than 0"),
])
def test_bad_scheme_or_step(scheme, dc, words):
    with pytest.raises(UserError) as info:
        RIG.solve({}, scheme, dc=dc)
    assert words in str(info.value)
    with pytest.raises(UserError):
        check_combine(scheme, dc)


def test_state_dict_and_array_give_the_same_face():
    space = ControlSpace(tuple(Control(n, "vector") for n in ("jaw_open", *MUSCLES.names)))
    state = FaceState(space)
    state.set("muscle_0", 0.3)
    state.set("muscle_2", 0.9)
    state.set("jaw_open", 0.7)  # not a control of this rig: ignored by the muscle stage
    by_state = RIG.solve(state)
    np.testing.assert_array_equal(by_state, RIG.solve({"muscle_0": 0.3, "muscle_2": 0.9}))
    np.testing.assert_array_equal(by_state, RIG.solve(np.array([0.3, 0.0, 0.9])))
    assert np.abs(by_state - MESH.vertices).max() > 0.01
    state.levels[1] = 2.0  # written around FaceState.set: still caught
    with pytest.raises(UserError, match="outside"):
        RIG.solve(state)


def test_a_state_of_another_space_leaves_unknown_muscles_at_rest():
    state = FaceState(ControlSpace((Control("muscle_1", "vector"),)))
    state.set("muscle_1", 0.8)
    np.testing.assert_array_equal(RIG.solve(state), RIG.solve({"muscle_1": 0.8}))


def test_rest_levels_give_the_rest_mesh():
    np.testing.assert_array_equal(RIG.solve({}), MESH.vertices)
    for scheme in ("sequential", "sum"):
        np.testing.assert_array_equal(RIG.solve(np.zeros(3), scheme), MESH.vertices)


@pytest.mark.parametrize("dc", [0.2, 0.15, 0.3, 1.0, 2.0])
def test_schedule_sums_to_levels_in_steps_of_at_most_dc(dc):
    levels = np.array([0.0, 0.1, 0.2, 0.5, 0.6, 1.0, -0.7])
    plan = schedule(levels, dc)
    np.testing.assert_allclose(plan.sum(axis=0), levels, atol=1e-12)
    assert np.all(np.abs(plan) <= dc + 1e-12)
    assert len(plan) == max(math.ceil(abs(v) / dc - 1e-9) for v in levels)
    for c, level in enumerate(levels):
        steps = plan[:, c]
        n = np.count_nonzero(steps)
        assert np.all(steps[:n] != 0) and np.all(steps[n:] == 0)   # contiguous from the start
        assert np.all(np.abs(steps[: max(n - 1, 0)]) == pytest.approx(dc))  # full steps, then the rest
        assert np.all(np.sign(steps[:n]) == np.sign(level))
    assert schedule(np.zeros(4), dc).shape == (0, 4)


def test_out_must_be_a_contiguous_float64_array():
    for bad in (np.empty((3, len(MESH.vertices))).T, np.empty(MESH.vertices.shape, np.float32),
                np.empty((4, 3))):
        with pytest.raises(ValueError, match="C-contiguous float64"):
            RIG.solve(np.full(3, 0.5), out=bad)


def test_levels_that_are_not_numbers():
    with pytest.raises(UserError, match="levels must be numbers"):
        RIG.solve(["a", "b", "c"])
