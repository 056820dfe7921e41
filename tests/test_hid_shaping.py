"""Radial dead zone, calibration and hat directions."""

import math

import pytest
from hypothesis import given, settings, strategies as st

from puppeteer.inputs.hid.shaping import (AxisCalibration, CalibrationCapture, hat_buttons,
                                          radial_dead_zone)

unit = st.floats(-1.0, 1.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(unit, unit, st.floats(0.0, 0.5))
def test_radial_dead_zone_keeps_direction_and_bounds(x, y, dz):
    ox, oy = radial_dead_zone(x, y, dz)
    r, out = math.hypot(x, y), math.hypot(ox, oy)
    assert out <= 1.0 + 1e-9
    if r <= dz:
        assert (ox, oy) == (0.0, 0.0)
    elif out > 0:
        assert math.isclose(math.atan2(oy, ox), math.atan2(y, x), abs_tol=1e-9)
        assert out <= r + 1e-9 or r > 1.0


def test_radial_dead_zone_is_continuous_at_its_edge_and_reaches_one():
    just_out = radial_dead_zone(0.1000001, 0.0, 0.1)
    assert just_out[0] < 1e-5
    assert radial_dead_zone(0.0, -1.0, 0.1) == pytest.approx((0.0, -1.0))
    # a diagonal push beyond the dead zone keeps both components (a square zone would not)
    x, y = radial_dead_zone(0.09, 0.09, 0.1)
    assert x > 0 and y > 0 and math.isclose(x, y)


def test_calibration_scales_each_side_of_an_off_centre_rest():
    cal = AxisCalibration(10, 140, 250)
    assert cal.signed(140) == 0.0
    assert cal.signed(10) == -1.0 and cal.signed(250) == 1.0
    assert cal.signed(75) == pytest.approx(-0.5) and cal.signed(195) == pytest.approx(0.5)
    assert cal.signed(400) == 1.0 and cal.unit(-5) == 0.0
    assert AxisCalibration.from_range(0, 255).centre == 128
    assert AxisCalibration.from_range(-32768, 32767).centre == 0


def test_capture_learns_range_and_rest():
    cap = CalibrationCapture(rest=131)
    for raw in (131, 20, 250, 90, 3, 240):
        cap.observe(raw)
    cal = cap.result()
    assert (cal.minimum, cal.centre, cal.maximum) == (3, 131, 250)


def test_hat_positions_to_directions():
    assert hat_buttons(0) == (1, 0, 0, 0)
    assert hat_buttons(3) == (0, 1, 1, 0)      # south-east
    assert hat_buttons(7) == (1, 0, 0, 1)      # north-west
    assert hat_buttons(-1) == hat_buttons(8) == (0, 0, 0, 0)
    assert hat_buttons(1, positions=4) == (0, 1, 0, 0)
