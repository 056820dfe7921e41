"""Shapes: input range, dead zones, invert, gamma, s-curve, tables, and the inverse used by feedback."""

import pytest
from hypothesis import given, settings, strategies as st

from puppeteer.mapping.curves import Shape, check_table, s_curve

unit = st.floats(0.0, 1.0)


def test_linear_identity_and_input_range():
    assert [Shape()(x) for x in (0.0, 0.3, 1.0)] == [0.0, 0.3, 1.0]
    ranged = Shape(low=0.2, high=0.6)
    assert ranged(0.1) == 0.0 and ranged(0.7) == 1.0
    assert ranged(0.4) == pytest.approx((0.4 - 0.2) / (0.6 - 0.2))


def test_deadzone_at_both_ends_keeps_full_range():
    d = 0.1
    shape = Shape(deadzone=d)
    assert shape(d * 0.9) == 0.0 and shape(1 - d * 0.9) == 1.0
    assert shape(0.5) == pytest.approx(0.5)
    assert 0.0 < shape(d + 0.01) < 0.05


def test_center_deadzone_holds_the_middle():
    c = 0.05
    shape = Shape(center_deadzone=c)
    assert shape(0.5 - c * 0.9) == 0.5 == shape(0.5 + c * 0.9)
    assert shape(0.0) == 0.0 and shape(1.0) == 1.0
    assert shape(0.5 + c + 0.01) > 0.5


def test_invert_reverses():
    assert Shape(invert=True)(0.25) == pytest.approx(0.75)


@pytest.mark.parametrize("g", [0.5, 2.0, 3.0])
def test_gamma(g):
    x = 0.4
    assert Shape(curve="gamma", gamma=g)(x) == pytest.approx(x ** g)


def test_s_curve_symmetric_and_steeper_in_the_middle():
    k = 3.0
    shape = Shape(curve="s-curve", steepness=k)
    assert shape(0.5) == pytest.approx(0.5)
    assert shape(0.2) + shape(0.8) == pytest.approx(1.0)
    assert shape(0.2) < 0.2 and shape(0.8) > 0.8
    assert s_curve(0.3, 1.0) == pytest.approx(0.3)   # steepness 1 is linear


def test_table_interpolates_between_points():
    pts = [[0.0, 0.0], [0.5, 0.2], [1.0, 1.0]]
    xs, ys = check_table(pts)
    shape = Shape(curve="table", points=(tuple(xs), tuple(ys)))
    assert shape(0.25) == pytest.approx(0.1)
    assert shape(0.75) == pytest.approx(0.6)


@pytest.mark.parametrize("bad", [[[0, 0]], [[0, 0], [0, 1]], [[0, 0], [1.5, 1]], [[0, 0], "x"]])
def test_bad_tables_are_refused(bad):
    with pytest.raises(ValueError):
        check_table(bad)


shapes = st.builds(Shape, low=st.just(0.0), high=st.just(1.0), deadzone=st.floats(0, 0.2),
                   invert=st.booleans(), curve=st.sampled_from(["linear", "gamma", "s-curve"]),
                   gamma=st.floats(0.3, 3.0), steepness=st.floats(1.0, 4.0))


@settings(max_examples=80, deadline=None)
@given(shapes, unit)
def test_inverse_finds_an_input_that_gives_the_value(shape, y):
    lo, hi = sorted((shape(0.0), shape(1.0)))
    target = min(hi, max(lo, y))
    assert shape(shape.inverse(target)) == pytest.approx(target, abs=1e-3)  # feedback is 7-bit


@settings(max_examples=80, deadline=None)
@given(shapes, unit, unit)
def test_every_shape_is_monotonic_and_in_range(shape, a, b):
    a, b = sorted((a, b))
    ya, yb = shape(a), shape(b)
    assert 0.0 <= ya <= 1.0 and 0.0 <= yb <= 1.0
    assert (yb >= ya - 1e-12) if not shape.invert else (yb <= ya + 1e-12)
