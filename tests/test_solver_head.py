"""The solver on the real default head (with test muscles: the head's own are the rig data's job)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from puppeteer.face import reference
from puppeteer.face.mesh import REGIONS
from puppeteer.face.muscles import muscles_from_dict
from puppeteer.face.rig import FaceRig


def mirrored_pair(head):
    """A cheek muscle on the subject's right and its mirror image on the left."""
    corner = head.landmarks["mouth_corner_right"]
    cheek = head.landmarks["cheek_right"]

    def muscle(sign, side):
        flip = np.array([sign, 1.0, 1.0])
        return {"attachment": (flip * (cheek + [-1.0, 0.5, -1.5])).tolist(),
                "insertion": (flip * corner).tolist(), "zone_angle": 35.0, "rs": 4.0, "rf": 7.5, "k": 0.9,
                "regions": [f"{side}_lower_face", f"{side}_middle_face"], "au": ["AU12"]}
    return muscles_from_dict({"muscle": {"test_right": muscle(1.0, "right"), "test_left": muscle(-1.0, "left")}})


@pytest.fixture(scope="module")
def mirror_index(head):
    flipped = head.vertices * [-1.0, 1.0, 1.0]
    dist, idx = cKDTree(head.vertices).query(flipped)
    assert dist.max() < 1e-6, "the default head is built mirror-symmetric"
    return idx


def test_one_sided_activation_mirrors(head, mirror_index):
    rig = FaceRig(head, mirrored_pair(head))
    right = rig.solve({"test_right": 0.8}) - head.vertices
    left = rig.solve({"test_left": 0.8}) - head.vertices
    assert np.abs(right).max() > 0.2
    moved = np.linalg.norm(right, axis=1) > 0
    assert np.all(head.vertices[moved, 0] < 0)  # the subject's right is -x
    np.testing.assert_allclose(left[mirror_index] * [-1.0, 1.0, 1.0], right, atol=1e-5)


def test_moves_the_mouth_corner_towards_the_attachment(head):
    rig = FaceRig(head, mirrored_pair(head))
    corner = int(np.argmin(np.linalg.norm(head.vertices - head.landmarks["mouth_corner_right"], axis=1)))
    shift = rig.solve({"test_right": 1.0})[corner] - head.vertices[corner]
    towards = rig.muscles.v1[0] - head.vertices[corner]
    assert shift @ towards > 0.5 * np.linalg.norm(shift) * np.linalg.norm(towards)


def test_equals_the_reference_on_the_head(head):
    rng = np.random.default_rng(8)
    muscles = reference.random_muscles(rng, head, 3, under_skin=True)
    levels = np.array([0.9, 0.5, 0.3])
    got = FaceRig(head, muscles).solve(levels)
    want = reference.solve(head.vertices, head.region, muscles, levels)
    assert np.abs(want - head.vertices).max() > 0.05
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-5)


def test_rest_of_head_never_moves_unless_flagged(head):
    flags = [REGIONS[n] for n in range(1, 11)]
    rng = np.random.default_rng(9)
    muscles = reference.random_muscles(rng, head, 6, flags="random", under_skin=True)
    table = {d.pop("name"): {**d, "regions": flags} for d in muscles.as_dicts()}
    rig = FaceRig(head, muscles_from_dict({"muscle": table}))
    shift = np.linalg.norm(rig.solve(np.ones(6)) - head.vertices, axis=1)
    assert shift[head.region != 11].max() > 0.05 and shift[head.region == 11].max() == 0.0
