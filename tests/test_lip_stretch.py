"""Stretched lips thin and press onto the teeth (puppeteer/face/lip_stretch.py): AU20 and a broad
smile thin the red, a pucker or a jaw opening does not, one side's muscle thins its own side,
and the skin round the lips follows without folding."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.face import measures
from puppeteer.face.controls import FaceState
from puppeteer.face.eyes import default_config
from puppeteer.face.rig import default_rig
from tests.mouth_support import mouth_of, posed

RIG = default_rig(0)
MOUTH = mouth_of(RIG)
FEATURES = measures.features(RIG.mesh, RIG.normals(RIG.mesh.vertices), default_config().iris_radius)
BOTH = ("risorius_right", "risorius_left")


def measured(levels: dict) -> dict[str, float]:
    return measures.measure(FEATURES, RIG.solve(levels, wrinkles=False))


def test_rest_pucker_and_jaw_do_not_thin():
    assert MOUTH.stretch.shares(MOUTH.surface.rest_controls).tolist() == [0.0, 0.0]
    for levels in ({"orbicularis_oris": 1.0}, {"jaw_open": 1.0}):
        _, controls = posed(RIG, levels)
        assert MOUTH.stretch.shares(controls).tolist() == [0.0, 0.0], levels


def test_thinning_grows_with_the_stretch_without_a_jump():
    thinning = [measured(dict.fromkeys(BOTH, level))["lip_thinning"] for level in np.linspace(0.0, 1.0, 11)]
    assert thinning[0] == pytest.approx(0.0, abs=1e-12)
    assert np.all(np.diff(thinning) >= -1e-9)
    assert np.max(np.diff(thinning)) < 0.06         # no step, in particular where the slack ends
    assert thinning[-1] >= 0.25


def test_a_one_sided_stretch_thins_its_own_side():
    """The left risorius thins the lips' left half and leaves their right corner's red alone."""
    vertices = RIG.solve({"risorius_left": 1.0}, wrinkles=False)
    right_share, left_share = MOUTH.stretch.shares(posed(RIG, {"risorius_left": 1.0})[1])
    assert right_share == 0.0 < left_share
    rest = RIG.mesh.vertices
    carried = MOUTH.surface.vertices
    far_right = carried[rest[carried, 0] < -1.0]
    assert len(far_right) > 20
    assert np.abs(vertices[far_right] - rest[far_right]).max() == 0.0


@pytest.mark.parametrize("levels", [dict.fromkeys(BOTH, 1.0), {"expression:fear": 1.0},
                                    {"expression:happiness": 1.0}, {"risorius_left": 1.0}])
def test_the_skin_round_the_lips_does_not_fold(levels):
    """No triangle of the lips or of their hand-over band into the skin turns over or turns
    sharply against its neighbours' rest orientation when the lips thin."""
    state = FaceState()
    for name, level in levels.items():
        state.set(name, level)
    posed_vertices = RIG.solve(state, wrinkles=False)
    rest = RIG.mesh.vertices
    tri = RIG.mesh.triangles
    near = np.isin(tri, MOUTH.surface.vertices).all(axis=1)

    def normals(v):
        a, b, c = (v[tri[near, k]] for k in range(3))
        n = np.cross(b - a, c - a)
        return n / np.linalg.norm(n, axis=1, keepdims=True)
    assert np.einsum("ij,ij->i", normals(rest), normals(posed_vertices)).min() > 0.5
