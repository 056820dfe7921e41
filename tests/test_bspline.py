"""The uniform cubic B-spline bases: partition of unity, derivatives, C2 joins, periodic wrap."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.face import bspline


def test_bells_over_a_point_sum_to_one():
    rng = np.random.default_rng(1)
    u, v = rng.random(200), rng.random(200)
    np.testing.assert_allclose(bspline.periodic(u, 24).sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(bspline.open_row(v, 6).sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(bspline.surface(u, v, 24, 6).sum(axis=1), 1.0, atol=1e-12)
    assert np.all(bspline.surface(u, v, 24, 6) >= 0.0)


def test_each_point_sees_four_controls_per_direction():
    u = np.linspace(0.013, 0.987, 57)
    assert np.all(np.count_nonzero(bspline.periodic(u, 24) > 0, axis=1) <= 4)
    assert np.all(np.count_nonzero(bspline.open_row(u, 6) > 0, axis=1) <= 4)


def test_periodic_row_wraps():
    u = np.linspace(0.0, 1.0, 31)
    np.testing.assert_allclose(bspline.periodic(u + 1.0, 24), bspline.periodic(u, 24), atol=1e-12)
    np.testing.assert_allclose(bspline.periodic(u - 3.0, 24, 2), bspline.periodic(u, 24, 2), atol=1e-9)


@pytest.mark.parametrize("derivative", [1, 2])
def test_derivatives_match_finite_differences(derivative):
    rng = np.random.default_rng(2)
    controls = rng.normal(size=(24 * 6, 3))
    u, v = rng.random(50) * 0.9 + 0.05, rng.random(50) * 0.9 + 0.05
    h = 1e-5
    for du, dv in ((derivative, 0), (0, derivative)):
        got = bspline.evaluate(controls, u, v, 24, 6, du, dv)
        step = np.array([h * (du > 0), h * (dv > 0)])
        lower = bspline.evaluate(controls, u - step[0], v - step[1], 24, 6, du - 1 if du else 0, dv - 1 if dv else 0)
        upper = bspline.evaluate(controls, u + step[0], v + step[1], 24, 6, du - 1 if du else 0, dv - 1 if dv else 0)
        np.testing.assert_allclose(got, (upper - lower) / (2 * h), rtol=1e-4, atol=1e-3)


def test_second_derivative_is_continuous_across_every_knot():
    rng = np.random.default_rng(3)
    controls = rng.normal(size=(24 * 6, 3))
    knots_u = np.arange(24) / 24
    v = np.full(24, 0.4)
    eps = 1e-9
    left = bspline.evaluate(controls, knots_u - eps, v, 24, 6, 2, 0)
    right = bspline.evaluate(controls, knots_u + eps, v, 24, 6, 2, 0)
    assert np.abs(left - right).max() < 1e-4 * np.abs(left).max()
    knots_v = np.array([1 / 3, 2 / 3])
    u = np.full(2, 0.37)
    left = bspline.evaluate(controls, u, knots_v - eps, 24, 6, 0, 2)
    right = bspline.evaluate(controls, u, knots_v + eps, 24, 6, 0, 2)
    assert np.abs(left - right).max() < 1e-4 * np.abs(left).max()
    # while the first derivative of the second, piecewise linear, changes slope there: the
    # check looks at the order where a cubic spline's smoothness ends
    slope = np.diff(bspline.bell(np.array([1.0 - 2e-3, 1.0 - 1e-3, 1.0 + 1e-3, 1.0 + 2e-3]), 2))
    assert abs(slope[0] - slope[2]) > 1e-4


def test_open_rows_need_four_controls():
    with pytest.raises(ValueError):
        bspline.open_centres(3)
    with pytest.raises(ValueError):
        bspline.bell(np.zeros(1), 3)
