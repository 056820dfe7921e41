"""The vectorised solver against the plain reference, and the properties of the three schemes."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from puppeteer.face import reference
from puppeteer.face.mesh import REGIONS
from puppeteer.face.muscles import muscles_from_dict
from puppeteer.face.rig import FaceRig
from puppeteer.face.solver import COMBINE, combine
from puppeteer.face.waters import MuscleStage, flagged_pairs

MESH = reference.synthetic_face()


FACE = tuple(REGIONS[n] for n in range(1, 11))


def two_muscles(x_apart: float, regions=FACE):
    """Two muscles whose cones lean towards each other, ``x_apart`` cm between attachments."""
    def one(x, lean):
        return {"attachment": [x, -1.0, 0.0], "insertion": [x + lean, 0.0, 3.0], "zone_angle": 60.0,
                "rs": 2.5, "rf": 6.0, "k": 1.0, "regions": list(regions), "au": ["AU12"]}
    return muscles_from_dict({"muscle": {"a": one(-x_apart / 2, 1.0), "b": one(x_apart / 2, -1.5)}})


def moved(rig, levels, scheme):
    return np.linalg.norm(rig.solve(levels, scheme) - MESH.vertices, axis=1) > 0


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), count=st.integers(1, 7), flags=st.sampled_from(["reach", "random"]),
       scheme=st.sampled_from(COMBINE), dc=st.sampled_from([0.2, 0.15, 0.5, 1.0]))
def test_vectorised_equals_reference(seed, count, flags, scheme, dc):
    rng = np.random.default_rng(seed)
    muscles = reference.random_muscles(rng, MESH, count, flags=flags)
    levels = rng.random(count) * (rng.random(count) < 0.8)
    got = FaceRig(MESH, muscles).solve(levels, scheme, dc=dc)
    want = reference.solve(MESH.vertices, MESH.region, muscles, levels, scheme, dc)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-5)


def test_random_cases_really_move_the_mesh():
    # Guard for the test above: its random muscles must act, or equality would prove nothing.
    rng = np.random.default_rng(7)
    shifts = []
    for _ in range(10):
        muscles = reference.random_muscles(rng, MESH, 4)
        shifts.append(np.abs(FaceRig(MESH, muscles).solve(np.full(4, 0.7)) - MESH.vertices).max())
    assert min(shifts) > 0.01


def test_overlapping_zones_schemes_differ_only_in_the_overlap():
    muscles = two_muscles(x_apart=3.0)
    rig = FaceRig(MESH, muscles)
    levels = {"a": 1.0, "b": 0.8}
    only_a = moved(rig, {"a": 1.0}, "parallel")
    only_b = moved(rig, {"b": 0.8}, "parallel")
    both = only_a & only_b
    assert both.sum() >= 5, "the test muscles must overlap"
    par, seq, add = (rig.solve(levels, s) for s in ("parallel", "sequential", "sum"))
    for other in (seq, add):
        gap = np.linalg.norm(par - other, axis=1)
        assert gap[both].max() > 1e-3                     # the schemes disagree in the overlap ...
        # ... only there, up to float32 rounding (under 1e-6 cm): a step from rest is the precomputed
        # float64 rest field, later steps run in float32, and the schemes start at rest differently
        np.testing.assert_allclose(par[~both], other[~both], rtol=0, atol=1e-6)
    assert np.linalg.norm(seq - add, axis=1)[both].max() > 1e-3


def test_separate_zones_all_schemes_agree():
    muscles = two_muscles(x_apart=11.0)
    rig = FaceRig(MESH, muscles)
    assert not (moved(rig, {"a": 1.0}, "parallel") & moved(rig, {"b": 1.0}, "parallel")).any()
    levels = {"a": 1.0, "b": 0.7}
    par = rig.solve(levels, "parallel")
    assert np.abs(par - MESH.vertices).max() > 0.1
    for scheme in ("sequential", "sum"):
        # to float32 rounding: see test_overlapping_zones_schemes_differ_only_in_the_overlap
        np.testing.assert_allclose(rig.solve(levels, scheme), par, rtol=0, atol=1e-6)


def test_sequential_depends_on_order_parallel_does_not():
    muscles = two_muscles(x_apart=3.0)
    swapped = muscles_from_dict({"muscle": {d.pop("name"): d for d in reversed(muscles.as_dicts())}})
    levels = {"a": 1.0, "b": 0.8}
    rig, rig_swapped = FaceRig(MESH, muscles), FaceRig(MESH, swapped)
    np.testing.assert_allclose(rig.solve(levels), rig_swapped.solve(levels), rtol=0, atol=1e-6)
    assert np.abs(rig.solve(levels, "sequential") - rig_swapped.solve(levels, "sequential")).max() > 1e-3


def test_bit_identical_whatever_came_before():
    rng = np.random.default_rng(3)
    muscles = reference.random_muscles(rng, MESH, 6)
    rig = FaceRig(MESH, muscles)
    a, b = rng.random(6), rng.random(6) * (rng.random(6) < 0.5)
    for scheme in COMBINE:
        first = rig.solve(a, scheme)
        rig.solve(b, scheme)
        for _ in range(20):  # many different active sets: the derived-data caches fill and reset
            rig.solve(rng.random(6) * (rng.random(6) < 0.5), scheme)
        np.testing.assert_array_equal(rig.solve(a, scheme), first)
        np.testing.assert_array_equal(FaceRig(MESH, muscles).solve(a, scheme), first)


def test_out_argument_is_overwritten_not_accumulated():
    muscles = reference.random_muscles(np.random.default_rng(4), MESH, 3)
    rig = FaceRig(MESH, muscles)
    out = np.full_like(MESH.vertices, 99.0)
    result = rig.solve(np.full(3, 0.6), out=out)
    assert result is out
    np.testing.assert_array_equal(out, rig.solve(np.full(3, 0.6)))


@pytest.mark.parametrize("scheme", COMBINE)
def test_cutoff_never_changes_the_result_when_regions_are_correct(scheme):
    rng = np.random.default_rng(11)
    for _ in range(5):
        muscles = reference.random_muscles(rng, MESH, 5, flags="reach")
        assert not muscles.regions.all(), "the cut-off must actually cut something"
        everywhere = muscles_from_dict({"muscle": {
            d.pop("name"): {**d, "regions": list(REGIONS.values())} for d in muscles.as_dicts()}})
        levels = rng.random(5)
        cut = FaceRig(MESH, muscles)
        every_pair = MuscleStage(everywhere, MESH.vertices, MESH.region, distance_cut=False)
        assert cut.n_pairs < every_pair.n_pairs == len(MESH.vertices) * 5
        full = combine(MESH.vertices, [every_pair], [levels], scheme)
        np.testing.assert_allclose(cut.solve(levels, scheme), full, rtol=0, atol=1e-12)
        ref_cut = reference.solve(MESH.vertices, MESH.region, muscles, levels, scheme)
        ref_all = reference.solve(MESH.vertices, MESH.region, muscles, levels, scheme, use_regions=False)
        np.testing.assert_allclose(ref_cut, ref_all, rtol=0, atol=1e-12)


def test_region_flags_cut_even_where_the_zone_reaches():
    levels = {"a": 1.0, "b": 1.0}
    reached = np.unique(MESH.region[moved(FaceRig(MESH, two_muscles(3.0)), levels, "parallel")])
    assert len(reached) >= 2
    keep = REGIONS[int(reached[0])]
    shift = np.linalg.norm(FaceRig(MESH, two_muscles(3.0, (keep,))).solve(levels) - MESH.vertices, axis=1)
    inside = MESH.region == reached[0]
    assert shift[inside].max() > 0.1
    assert shift[~inside].max() == 0.0


def test_motion_bound_holds():
    rng = np.random.default_rng(5)
    for _ in range(5):
        muscles = reference.random_muscles(rng, MESH, 6)
        rig = FaceRig(MESH, muscles)
        bound = rig.muscle_stage.motion_bound()
        for scheme in COMBINE:
            shift = np.linalg.norm(rig.solve(np.ones(6), scheme) - MESH.vertices, axis=1)
            assert np.all(shift <= bound * (1 + 1e-6))
        pv, pm = flagged_pairs(muscles, MESH.region)
        trivial = np.bincount(pv, muscles.k[pm], minlength=len(bound))
        assert np.all(bound <= trivial) and np.any(bound < trivial)  # the iteration tightened it
