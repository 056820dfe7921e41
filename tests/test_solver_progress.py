"""What the solver tells a stage each step: done, amounts, target, and unstepped controls."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.face.solver import Stage, combine


class Recorder(Stage):
    """Moves nothing; records every call."""

    def __init__(self, n: int, stepped=None) -> None:
        self.names = ("a", "b", "c")
        self.low, self.high = np.zeros(3), np.ones(3)
        self.stepped = stepped
        self.calls = []
        self.n = n

    def motion_bound(self):
        return np.zeros(self.n)

    def add_displacement(self, positions, amounts, delta, only=None):
        raise AssertionError("combine calls add_step")

    def add_step(self, positions, done, amounts, delta, only=None, target=None):
        self.calls.append((done.copy(), amounts.copy(), None if target is None else target.copy(), only))


REST = np.zeros((4, 3))
LEVELS = np.array([0.5, 0.0, 1.0])


def test_parallel_steps_report_progress_and_target():
    r = Recorder(4)
    combine(REST, [r], [LEVELS], "parallel", 0.2)
    assert len(r.calls) == 5
    total = np.zeros(3)
    for done, amounts, target, _ in r.calls:
        np.testing.assert_array_equal(done, total)
        np.testing.assert_array_equal(target, LEVELS)
        total += amounts
    np.testing.assert_allclose(total, LEVELS)


def test_unstepped_controls_take_their_level_in_the_first_step():
    r = Recorder(4, stepped=np.array([True, True, False]))
    combine(REST, [r], [LEVELS], "parallel", 0.2)
    assert len(r.calls) == 3                                    # ceil(0.5 / 0.2), not 5
    assert r.calls[0][1][2] == 1.0 and all(c[1][2] == 0.0 for c in r.calls[1:])
    only_unstepped = Recorder(4, stepped=np.array([True, True, False]))
    combine(REST, [only_unstepped], [np.array([0.0, 0.0, 0.7])], "parallel", 0.2)
    assert len(only_unstepped.calls) == 1 and only_unstepped.calls[0][1][2] == 0.7


@pytest.mark.parametrize("scheme", ["sequential", "sum"])
def test_one_control_at_a_time(scheme):
    r = Recorder(4, stepped=np.array([True, True, False]))
    combine(REST, [r], [LEVELS], scheme, 0.2)
    by_control = {}
    for done, amounts, target, only in r.calls:
        by_control.setdefault(only, []).append((done, amounts, target))
    assert sorted(by_control) == [0, 2] and len(by_control[2]) == 1 and len(by_control[0]) == 3
    done, amounts, target = by_control[2][0]
    expected_done = np.array([0.5, 0.0, 0.0]) if scheme == "sequential" else np.zeros(3)
    np.testing.assert_allclose(done, expected_done)
    np.testing.assert_allclose(target, expected_done + [0.0, 0.0, 1.0])
