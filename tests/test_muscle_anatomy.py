"""Each muscle of the default rig moves the skin the way anatomy says, and the sides mirror."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from puppeteer.face.mouth import MouthStage
from puppeteer.face.rig import default_rig


@pytest.fixture(scope="module")
def rig():
    return default_rig(0)


def nearest(rig, point):
    return int(cKDTree(rig.mesh.vertices).query(point)[1])


def moved(rig, name, level=1.0):
    return rig.solve({name: level}) - rig.mesh.vertices


def landmark_motion(rig, name, landmark):
    return moved(rig, name)[nearest(rig, rig.mesh.landmarks[landmark])]


def peak_motion(rig, name):
    """Displacement of the vertex that moves most."""
    d = moved(rig, name)
    return d[np.argmax(np.linalg.norm(d, axis=1))]


# (muscle, landmark or None for the most-moved vertex, check on the displacement (dx, dy, dz))
# Right side (-x): "lateral" is -x, "medial" +x.
EXPECTED = [
    ("frontalis_inner_right", "brow_right_inner", lambda d: d[1] > 0.2),
    ("frontalis_major_right", None, lambda d: d[1] > 0.2),
    ("frontalis_outer_right", "brow_right_outer", lambda d: d[1] > 0.15),
    ("corrugator_supercilii_right", None, lambda d: d[0] > 0.1 and d[1] < 0),
    ("procerus", None, lambda d: d[1] < -0.1),
    ("depressor_supercilii_right", "brow_right_inner", lambda d: d[1] < -0.3 and abs(d[0]) < abs(d[1])),
    ("levator_labii_superioris_alaeque_nasi_right", None, lambda d: d[1] > 0.1),
    ("levator_labii_superioris_right", "upper_lip_outer", lambda d: d[1] > 0.0),
    ("zygomatic_minor_right", None, lambda d: d[1] > 0.1 and d[0] < 0),
    ("zygomatic_major_right", "mouth_corner_right", lambda d: d[1] > 0.2 and d[0] < -0.2 and d[2] < 0),
    ("levator_anguli_oris_right", "mouth_corner_right", lambda d: d[1] > 0.1),
    ("buccinator_right", "mouth_corner_right", lambda d: d[0] < -0.15 and d[2] < 0),
    ("risorius_right", "mouth_corner_right", lambda d: d[0] < -0.2 and abs(d[1]) < abs(d[0])),
    ("depressor_anguli_oris_right", "mouth_corner_right", lambda d: d[1] < -0.2),
    ("depressor_labii_inferioris_right", None, lambda d: d[1] < -0.15),
    ("mentalis", "chin", lambda d: d[1] > 0.15),
]


@pytest.mark.parametrize("muscle,landmark,check", EXPECTED, ids=[e[0] for e in EXPECTED])
def test_muscle_moves_its_landmark_the_anatomical_way(rig, muscle, landmark, check):
    d = peak_motion(rig, muscle) if landmark is None else landmark_motion(rig, muscle, landmark)
    assert check(d), f"{muscle} moved {landmark or 'its peak vertex'} by {np.round(d, 3)}"


def test_every_muscle_is_checked_on_one_side(rig):
    checked = {m.removesuffix("_right") for m, _, _ in EXPECTED}
    sided = {n.removesuffix("_right").removesuffix("_left") for n in rig.muscles.names}
    assert sided <= checked


def lip_surface_vertices(rig):
    """Vertices the lip surface carries: one surface across the midline, so a muscle of one side
    that moves the lips' middle moves them a little on the other side too (no crease there)."""
    mouth = [s for s in rig.stages if isinstance(s, MouthStage)]
    out = np.zeros(rig.mesh.n_vertices, dtype=bool)
    for stage in mouth:
        out[stage.surface.vertices] = True
    return out


def test_muscles_stay_on_their_side_and_regions(rig):
    v = rig.mesh.vertices
    lips = lip_surface_vertices(rig)
    middle = lips & (np.abs(v[:, 0]) < 1.0)
    for name in rig.muscles.names:
        d = np.linalg.norm(moved(rig, name), axis=1)
        if name.endswith("_right"):
            assert np.all(d[(v[:, 0] > 0) & ~middle] == 0), name
        if name.endswith("_left"):
            assert np.all(d[(v[:, 0] < 0) & ~middle] == 0), name
        side = v[:, 0] > 0 if name.endswith("_right") else v[:, 0] < 0
        if name.endswith(("_right", "_left")) and (side & middle).any():
            assert d[side & middle].max() <= 0.5 * d.max(), name
        assert np.all(d[rig.mesh.region == 11] == 0), name       # the rest of the head never moves
        assert d.max() > 0.05, f"{name} moves nothing"


@pytest.mark.parametrize("base", sorted({n.removesuffix("_right") for n in default_rig(0).muscles.names
                                          if n.endswith("_right")}))
def test_left_is_the_mirror_of_right(rig, base):
    v = rig.mesh.vertices
    mirror = cKDTree(v).query(v * [-1, 1, 1])[1]
    right = rig.solve({f"{base}_right": 0.8})
    left = rig.solve({f"{base}_left": 0.8})
    assert np.abs(left[mirror] - right * [-1, 1, 1]).max() < 1e-9
