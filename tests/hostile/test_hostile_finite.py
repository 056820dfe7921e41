"""Non-finite values from outside never reach a filter, and filters never hold NaN."""

import math

import pytest

from puppeteer.inputs.events import ControlEvent
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.filters import Hysteresis, OneEuro, Slew
from puppeteer.mapping.loader import parse_mapping
from puppeteer.takes.format import event_from
from tests.inputs_support import cc_event

SMOOTHED = ('[[map]]\ncontrol = "cc:1:0"\ntarget = "zygomatic_major_left"\nsmoothing = true\n'
            'jitter = 0.01\nslew = 20\n')


def test_a_null_value_replayed_from_a_take_is_dropped_and_counted(state):
    engine = MappingEngine(state, parse_mapping(SMOOTHED, "t.toml", state.space))
    bad = event_from({"device": "dev", "control": "cc:1:0", "raw": 3, "value": None, "t": 1.0})
    engine.step([cc_event("cc:1:0", 60)], 1.0)
    engine.step([bad], 1.01)
    for k in range(40):
        engine.step([cc_event("cc:1:0", 127)], 1.02 + k * 0.05)
    level = state.get("zygomatic_major_left")
    assert math.isfinite(level) and level > 0.9          # the smile follows the fader again
    assert engine.stats["non_finite"] == 1 and engine.by_device["dev"]["non_finite"] == 1


@pytest.mark.parametrize("field", ["value", "velocity", "timestamp"])
def test_every_non_finite_field_is_dropped_before_the_observers(state, field):
    engine = MappingEngine(state, parse_mapping(SMOOTHED, "t.toml", state.space))
    seen = []
    engine.observe(seen.append)
    values = {"value": 0.5, "velocity": 0.0, "timestamp": 1.0, field: float("inf")}
    engine.step([ControlEvent("dev", "cc:1:0", 64, values["value"], values["timestamp"], "cc",
                              velocity=values["velocity"])], 1.0)
    assert seen == [] and engine.stats["non_finite"] == 1


def test_filters_ignore_nan_and_infinity_and_keep_their_value():
    for f in (OneEuro(), Slew(2.0)):
        assert f(0.25, 1.0) == 0.25
        assert f(float("nan"), 1.1) == 0.25 and f(0.25, float("inf")) == 0.25
        assert math.isfinite(f(0.5, 1.2))
    h = Hysteresis(0.1)
    assert h(0.5) == 0.5 and h(float("nan")) == 0.5 and h(0.9) == 0.9
