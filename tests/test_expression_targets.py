"""Every expression target of scripts/measure_expressions.py holds on the solved default mesh.

The targets (issue 19) are what makes the emotions read: a relaxed neutral lid, AU4 that lowers
the brows and draws them in, AU9 that wrinkles the nose, fear apart from surprise, the angry
glare at half strength. Each is one measurement of the solved mesh against its bound.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from puppeteer.face import measures

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "measure_expressions.py"
_spec = importlib.util.spec_from_file_location("measure_expressions", SCRIPT)
targets = importlib.util.module_from_spec(_spec)
sys.modules["measure_expressions"] = targets   # dataclasses look their module up
_spec.loader.exec_module(targets)


@pytest.fixture(scope="module")
def measurer():
    return targets.Measurer()


@pytest.mark.parametrize("target", targets.TARGETS,
                         ids=[f"{t.state or 'neutral'}:{t.measurement}" for t in targets.TARGETS])
def test_target_is_met_on_the_solved_mesh(measurer, target):
    value = measurer.value(target)
    assert targets.met(target, value), f"{target.state or 'neutral'} {target.measurement} = {value:.3f}, want {target.bounds()}"


def test_the_rest_face_measures_no_motion(measurer):
    rest = measurer.of("")
    for name in ("brow_inner_lowered", "brow_inner_medial", "ala_raised", "upper_lip_raised",
                 "mouth_corner_lateral", "lower_lid_raise", "glabella_relief", "nasolabial_deepened",
                 "lip_thinning", "lips_pressed"):
        assert abs(rest[name]) < 1e-9, name


def test_measurements_see_a_moved_feature(measurer):
    """A brow head moved down by hand reads as lowered by that much (the measure is not blind)."""
    f = measurer.features
    posed = f.rest.copy()
    for side in measures.SIDES:
        posed[f.brow_inner[side], 1] -= 0.25
    posed[f.mouth_corner["right"], 0] -= 0.4
    m = measures.measure(f, posed)
    assert m["brow_inner_lowered"] == pytest.approx(0.25)
    assert m["mouth_corner_lateral.right"] == pytest.approx(0.4)
    assert m["mouth_corner_lateral"] == pytest.approx(0.0)   # the weaker side did not move


def test_lip_measures_read_a_thinned_lip(measurer):
    """The upper lip's red squeezed by hand to half its height towards the seam, the lips moved
    back: the thinning and the press read as that, the lower lip as untouched."""
    f = measurer.features
    posed = f.rest.copy()
    upper = f.lip_midline["upper"]
    seam = posed[upper, 1].min()
    posed[upper, 1] = seam + 0.5 * (posed[upper, 1] - seam)
    both = np.concatenate([upper, f.lip_midline["lower"]])
    posed[both, 2] -= 0.2
    m = measures.measure(f, posed)
    rest = measures.measure(f, f.rest)
    assert m["upper_lip_thinning"] == pytest.approx(0.5)
    assert m["lower_lip_thinning"] == pytest.approx(0.0)
    assert m["lip_thinning"] == pytest.approx(0.5 * rest["upper_lip_red_height"] / rest["lip_red_height"])
    assert m["mouth_height"] == pytest.approx(rest["mouth_height"] - 0.5 * rest["upper_lip_red_height"])
    assert m["mouth_opening"] == pytest.approx(rest["mouth_opening"])
    assert m["lips_pressed"] == pytest.approx(0.2)


def test_sides_mirror(measurer):
    m = measurer.of("au:AU4=1")
    for name in ("brow_inner_lowered", "brow_inner_medial", "lower_lid_raise"):
        assert m[f"{name}.right"] == pytest.approx(m[f"{name}.left"], abs=1e-6)
    assert np.isfinite(list(m.values())).all()
