"""Wrinkles and bulges (paper 4): the amplitude profile, max-combination, the shading fix, the switch.

Most checks run on a flat patch in the z = 0 plane with a muscle lying along -y in it, where the
paper's formula can be written down directly: the normal is +z, so a vertex's height is its
wrinkle amplitude.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from puppeteer.face import geometry
from puppeteer.face.mesh import SUBREGIONS, FaceMesh
from puppeteer.face.muscles import muscles_from_dict
from puppeteer.face.rig import FaceRig, default_rig

THETA, RF, NW, HEIGHT = 30.0, 4.0, 3, 0.1
FAR = RF * math.cos(math.radians(THETA))        # |v1 v3|
L = 0.75 * FAR
B = L / (2 * NW)


def paper_amplitude(l):
    """Paper section 4 (docs/paper-map.md), written out: b = L / 2Nw, u = l - floor(l Nw / L) L / Nw, a (1 - (u - b)^2 / b^2)."""
    u = l - np.floor(l * NW / L) * L / NW
    return np.where((l >= 0) & (l <= L), HEIGHT * (1 - (u - B) ** 2 / B ** 2), 0.0)


def flat_patch(step_y: float = 2 * B / 8, step_x: float = 0.1) -> FaceMesh:
    """A grid whose rows lie at l = 0, step_y, 2 step_y, ... from the line pt-pr (v1 at the origin)."""
    ys = -FAR + step_y * np.arange(-4, int(FAR / step_y) + 1)
    xs = step_x * np.arange(-20, 21)
    gx, gy = np.meshgrid(xs, ys)
    v = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    nx = len(xs)
    quads = [(r * nx + c, r * nx + c + 1, (r + 1) * nx + c + 1, (r + 1) * nx + c)
             for r in range(len(ys) - 1) for c in range(nx - 1)]
    q = np.array(quads)
    tri = np.concatenate([q[:, [0, 1, 2]], q[:, [0, 2, 3]]])       # counter-clockwise seen from +z
    n = len(v)
    return FaceMesh(vertices=v, triangles=tri.astype(np.int32), region=np.full(n, 5, np.int8),
                    subregions={s: np.zeros(n, bool) for s in SUBREGIONS},
                    tint=np.zeros((n, 2), np.float32))


def muscle(name="m", x=0.0, k=0.0, count=NW, height=HEIGHT, theta=THETA, rf=RF, length=3.0):
    return name, {"attachment": [x, 0.0, 0.0], "insertion": [x, -length, 0.0], "zone_angle": theta,
                  "rs": 0.6 * rf, "rf": rf, "k": k, "regions": ["right_upper_face"], "au": ["AU1"],
                  "wrinkle_height": height, "wrinkle_count": count}


def rig_of(*entries, wrinkles=True) -> FaceRig:
    return FaceRig(flat_patch(), muscles_from_dict({"muscle": dict(entries)}), wrinkles=wrinkles)


def distance_to_pt_pr(points):
    return FAR + points[:, 1]          # v1 at the origin, the axis along -y


def test_profile_on_the_axis_is_the_papers_parabola_train():
    rig = rig_of(muscle())
    v = rig.mesh.vertices
    z = rig.solve({"m": 1.0})[:, 2]
    on_axis = np.abs(v[:, 0]) < 1e-9
    l = distance_to_pt_pr(v[on_axis])
    assert np.allclose(z[on_axis], paper_amplitude(l), atol=1e-12)
    assert z[on_axis].max() == pytest.approx(HEIGHT)           # the crests reach a
    assert np.count_nonzero(z[on_axis] > 0.99 * HEIGHT) == NW  # one crest per wrinkle


def test_profile_follows_the_rest_positions_and_the_contraction():
    # k > 0 moves the vertices towards v1 in the plane; the heights are still those of their rest l
    rig = rig_of(muscle(k=0.4))
    v = rig.mesh.vertices
    on_axis = np.abs(v[:, 0]) < 1e-9
    for c in (0.3, 1.0):
        posed = rig.solve({"m": c})
        assert np.abs(posed[on_axis, :2] - v[on_axis, :2]).max() > 0.05       # it did move
        assert np.allclose(posed[on_axis, 2], c * paper_amplitude(distance_to_pt_pr(v[on_axis])), atol=1e-12)


def test_nothing_outside_the_zone_and_a_fade_at_its_sides():
    rig = rig_of(muscle())
    v = rig.mesh.vertices
    z = rig.solve({"m": 1.0})[:, 2]
    l = distance_to_pt_pr(v)
    alpha = np.degrees(np.arctan2(np.abs(v[:, 0]), -v[:, 1]))
    assert np.all(z[(l < 0) | (l > L) | (alpha > THETA)] == 0.0)
    near_edge = (alpha > 0.97 * THETA) & (alpha <= THETA)
    assert near_edge.any() and z[near_edge].max() < 0.02 * HEIGHT     # no step at the cone's edge
    inner = alpha < 0.5 * THETA
    assert np.allclose(z[inner], paper_amplitude(l[inner]), atol=1e-12)


def test_overlapping_muscles_take_the_maximum():
    a, b = muscle("a", x=0.0), muscle("b", x=0.35, count=2, height=0.07)
    both = rig_of(a, b).solve({"a": 0.8, "b": 1.0})[:, 2]
    only_a = rig_of(a).solve({"a": 0.8})[:, 2]
    only_b = rig_of(b).solve({"b": 1.0})[:, 2]
    assert np.allclose(both, np.maximum(only_a, only_b), atol=1e-12)
    assert np.any((only_a > 0) & (only_b > 0) & (only_a != only_b))     # they do overlap


def test_inner_feet_use_their_triangles_normals():
    rig = rig_of(muscle())
    posed = rig.frame({"m": 1.0})
    v = rig.mesh.vertices
    l = distance_to_pt_pr(v)
    central = np.abs(v[:, 0]) < 0.3
    feet = central & np.isclose(l[:, None], 2 * B * np.arange(1, NW)).any(axis=1)
    crests = central & np.isclose(l[:, None], B + 2 * B * np.arange(NW)).any(axis=1)
    assert feet.sum() >= 2 * (NW - 1) and crests.any()
    assert np.allclose(posed.facets[feet], 1.0) and np.all(posed.facets[crests] == 0.0)
    corners = geometry.corner_normals(posed.vertices, rig.mesh.triangles, posed.normals, posed.facets)
    faces = geometry.face_normals(posed.vertices, rig.mesh.triangles)
    tri = rig.mesh.triangles
    at_foot = feet[tri]
    assert np.allclose(corners[at_foot], np.repeat(faces[:, None], 3, axis=1)[at_foot], atol=1e-12)
    # and that differs from the averaged normal, which the fix is for
    tilt = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", corners[at_foot], posed.normals[tri][at_foot]), -1, 1)))
    assert tilt.max() > 5.0
    at_crest = crests[tri]
    assert np.allclose(corners[at_crest], posed.normals[tri][at_crest], atol=1e-12)


def test_no_crease_shading_where_the_mesh_cannot_resolve_the_wrinkles():
    # two vertices per wrinkle: the triangles at a foot span a whole bump, their normals would be facets
    coarse = FaceRig(flat_patch(step_y=B, step_x=B), muscles_from_dict({"muscle": dict([muscle()])}))
    fine = rig_of(muscle())
    assert fine.frame({"m": 1.0}).facets.max() == pytest.approx(1.0)
    assert coarse.frame({"m": 1.0}).facets.max() == 0.0
    assert np.abs(coarse.solve({"m": 1.0})[:, 2]).max() > 0.05        # the wrinkles are still raised


def test_no_crease_shading_at_rest_or_with_wrinkles_off():
    rig = rig_of(muscle())
    assert not rig.frame({"m": 0.0}).facets.any()
    assert not rig.frame({"m": 1.0}, wrinkles=False).facets.any()


def test_the_switch_turns_wrinkles_off_on_the_rig_and_per_solve():
    on, off = rig_of(muscle(k=0.3)), rig_of(muscle(k=0.3), wrinkles=False)
    levels = {"m": 0.9}
    assert np.abs(on.solve(levels)[:, 2]).max() > 0.05
    assert np.array_equal(off.solve(levels), on.solve(levels, wrinkles=False))
    assert np.all(off.solve(levels)[:, 2] == 0.0)
    assert np.array_equal(off.solve(levels, wrinkles=True), on.solve(levels))


# --- the default head ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def head_rig():
    return default_rig(0)


def heights(rig, levels):
    return np.linalg.norm(rig.solve(levels) - rig.solve(levels, wrinkles=False), axis=1)


def crossings(values):
    """How often a profile crosses its mean: twice per wrinkle."""
    s = np.sign(values - values.mean())
    return int(np.count_nonzero(s[1:] != s[:-1]))


def test_frontalis_folds_the_forehead_in_horizontal_lines(head_rig):
    names = [n for n in head_rig.controls if n.startswith("frontalis")]
    h = heights(head_rig, {n: 1.0 for n in names})
    v = head_rig.mesh.vertices
    assert np.all(h[~np.isin(head_rig.mesh.region, (5, 10))] == 0.0)      # forehead only
    column = (np.abs(v[:, 0] + 1.5) < 0.25) & (h > 0)
    rising = h[column][np.argsort(v[column, 1])]
    assert crossings(rising) >= 4                       # up the forehead: several wrinkles
    row = (np.abs(v[:, 1] - 6.33 + 0.047 * v[:, 0] ** 2) < 0.05) & (np.abs(v[:, 0]) < 3.5)
    assert h[row].min() > 0.5 * h[row].max()            # along a crest line: one ridge


def test_corrugator_folds_between_the_brows_vertically(head_rig):
    h = heights(head_rig, {"corrugator_supercilii_right": 1.0})
    v = head_rig.mesh.vertices
    band = (np.abs(v[:, 1] - 4.4) < 0.3) & (h > 0)
    across = h[band][np.argsort(v[band, 0])]
    assert crossings(across) >= 2 and v[band, 0].max() > -1.0     # varies across x, reaches the glabella


def test_zygomatic_major_raises_one_cheek_bulge_and_lips_stay_smooth(head_rig):
    h = heights(head_rig, {"zygomatic_major_right": 1.0})
    v = head_rig.mesh.vertices
    assert h.max() > 0.3
    top = v[np.argmax(h)]
    corner = head_rig.mesh.landmarks["mouth_corner_right"]
    assert top[0] < corner[0] and top[1] > corner[1]          # lateral to and above the mouth corner
    lips = head_rig.mesh.subregions["upper_lip"] | head_rig.mesh.subregions["lower_lip"]
    assert np.all(h[lips] == 0.0)
