"""The warps (similarity, thin-plate spline), the placement of meshes with stated axes, and the OBJ
parser on arbitrary text."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from anymesh_support import MP_LANDMARKS, mediapipe_face
from puppeteer.errors import UserError
from puppeteer.face.anymesh.fit import rig_face
from puppeteer.face.anymesh.landmark_file import parse_landmarks
from puppeteer.face.anymesh.obj import load_obj, parse_obj
from puppeteer.face.anymesh.warp import Similarity, ThinPlate
from anymesh_support import MP_OBJ


def _points(seed: int, k: int = 24) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=(k, 3)) * 4.0


def test_similarity_recovers_a_known_one():
    src = _points(1)
    q, _ = np.linalg.qr(np.random.default_rng(2).normal(size=(3, 3)))
    rot = q * np.sign(np.linalg.det(q))
    fit = Similarity.fit(src, 2.5 * src @ rot.T + [1.0, -2.0, 3.0])
    assert abs(fit.scale - 2.5) < 1e-12 and np.allclose(fit.rotation, rot) and np.allclose(fit.translation, [1, -2, 3])


def test_thin_plate_interpolates_and_is_the_identity_on_equal_sets():
    src = _points(3)
    dst = src + np.random.default_rng(4).normal(size=src.shape) * 0.3
    spline = ThinPlate.fit(src, dst)
    assert np.allclose(spline(src), dst, atol=1e-9)
    probe = _points(5, 50)
    assert np.allclose(ThinPlate.fit(src, src)(probe), probe, atol=1e-9)
    affine = ThinPlate.fit(src, src @ np.diag([1.1, 0.9, 1.0]) + 0.5)           # an affine map is reproduced
    assert np.allclose(affine(probe), probe @ np.diag([1.1, 0.9, 1.0]) + 0.5, atol=1e-8)
    step = 1e-6
    numeric = np.stack([(spline(probe[0] + step * e) - spline(probe[0] - step * e)) / (2 * step) for e in np.eye(3)], 1)
    assert np.allclose(spline.jacobian(probe[0]), numeric, atol=1e-5)


def test_stated_axes_place_a_z_up_mesh_like_the_original():
    face, _ = mediapipe_face()
    obj = load_obj(MP_OBJ)
    # the same face with +z up and -y out of the face, in mm
    turned = 10.0 * obj.vertices[:, [0, 2, 1]] * [1.0, -1.0, 1.0]
    text = MP_LANDMARKS.read_text() + '\n[mesh]\nunits = "mm"\nup = "+z"\nout = "-y"\n'
    other = rig_face(turned, obj.triangles, parse_landmarks(text, "z-up.toml"), "z-up.obj")
    assert not other.placement.inferred_axes and other.placement.scale == 0.1
    # region of every source vertex, in both rigs: the warp moves with the face, so the stated
    # frame and the inferred one (which straightens the mask's small tilt) give the same regions
    mine = dict(zip(face.original.tolist(), face.mesh.region.tolist()))
    theirs = dict(zip(other.original.tolist(), other.mesh.region.tolist()))
    assert mine.keys() == theirs.keys()
    assert mine == theirs
    placed = other.mesh.vertices - other.placement.translation
    assert np.allclose(placed, obj.vertices[other.original], atol=1e-9)      # stated: the file's own frame


@settings(max_examples=60, deadline=None)
@given(st.text(alphabet="vf/ -0123456789.e#\nxgtn", max_size=300))
def test_obj_parser_raises_only_user_errors(text):
    try:
        obj = parse_obj(text)
    except UserError as err:
        assert "\n" not in str(err)
    else:
        assert obj.triangles.min() >= 0 and obj.triangles.max() < len(obj.vertices)
