"""The MediaPipe canonical face rigged from its landmarks, and the default head through the same path."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from anymesh_support import face_normals, landmark_vertex, mediapipe_face
from puppeteer.face.anymesh.fit import rig_face
from puppeteer.face.anymesh.landmark_file import LandmarkFile, parse_landmarks
from puppeteer.face.anymesh.obj import parse_obj
from puppeteer.face.anymesh.reference import landmark_text, reference_landmarks
from puppeteer.face.eyelids.geometry import adjacency
from puppeteer.face.head import build_head
from puppeteer.face.mesh import REGIONS
from puppeteer.face.rig import FaceRig, default_rig
from puppeteer.face.stages import default_stages

UP, DOWN, LATERAL, MEDIAL, BACK = "up", "down", "lateral", "medial", "back"
#: muscle (right side) -> (landmark it moves, the directions it moves it in); None: the skin it
#: moves most (no landmark lies in its zone: the nose wing, the nasolabial fold, between the brows)
ANATOMY = {
    "frontalis_inner": ("brow_{s}_inner", (UP,)),
    "frontalis_major": ("brow_{s}_inner", (UP,)),
    "frontalis_outer": ("brow_{s}_outer", (UP,)),
    "corrugator_supercilii": ("brow_{s}_inner", (MEDIAL, DOWN)),
    "levator_labii_superioris_alaeque_nasi": (None, (UP,)),
    "levator_labii_superioris": ("upper_lip_outer", (UP,)),
    "zygomatic_minor": (None, (UP,)),
    "zygomatic_major": ("mouth_corner_{s}", (UP, LATERAL)),
    "levator_anguli_oris": ("mouth_corner_{s}", (UP,)),
    "buccinator": ("mouth_corner_{s}", (LATERAL, BACK)),
    "risorius": ("mouth_corner_{s}", (LATERAL,)),
    "depressor_anguli_oris": ("mouth_corner_{s}", (DOWN,)),
    "depressor_labii_inferioris": ("lower_lip_outer", (DOWN,)),
    "procerus": (None, (DOWN,)),
    "mentalis": ("chin", (UP,)),
}


def _direction(name: str, side: str) -> np.ndarray:
    lateral = -1.0 if side == "right" else 1.0
    return {UP: np.array([0.0, 1.0, 0.0]), DOWN: np.array([0.0, -1.0, 0.0]), BACK: np.array([0.0, 0.0, -1.0]),
            LATERAL: np.array([lateral, 0.0, 0.0]), MEDIAL: np.array([-lateral, 0.0, 0.0])}[name]


def _cases():
    for base, (mark, dirs) in ANATOMY.items():
        for side in (("",) if base in ("procerus", "mentalis") else ("right", "left")):
            yield base, side, mark, dirs


@pytest.fixture(scope="module")
def mp():
    return mediapipe_face()


def test_every_region_is_non_empty_one_range_and_one_piece(mp):
    face, rig = mp
    mesh = rig.mesh
    assert np.all(np.diff(mesh.region) >= 0)                      # ordered: each region one range
    adj = adjacency(mesh.triangles, mesh.n_vertices).tocoo()
    for number, name in REGIONS.items():
        idx = np.flatnonzero(mesh.region == number)
        assert len(idx), name
        assert idx[-1] - idx[0] + 1 == len(idx), name
        keep = (mesh.region[adj.row] == number) & (mesh.region[adj.col] == number)
        graph = sp.coo_matrix((np.ones(keep.sum()), (adj.row[keep], adj.col[keep])), shape=adj.shape).tocsr()
        pieces, label = connected_components(graph[idx][:, idx], directed=False)
        if name != "rest_of_head":       # a mask has no back of the head: its two temples stay apart
            assert pieces == 1, f"{name} is in {pieces} pieces"
    for sub in ("upper_lip", "lower_lip", "eyebrows"):
        assert mesh.subregions[sub].any(), sub
    assert mesh.description().count("start vertex") == 11


def test_openings_were_cut_and_their_margins_are_lids_and_lips(mp):
    face, rig = mp
    assert set(face.openings) == {"eye_right", "eye_left", "mouth"}
    from puppeteer.face.geometry import boundary_vertices
    rim = boundary_vertices(rig.mesh.triangles, rig.mesh.n_vertices)
    for side in ("right", "left"):
        top, bottom = landmark_vertex(face, f"eye_{side}_top"), landmark_vertex(face, f"eye_{side}_bottom")
        assert rim[top] and rim[bottom]
        assert REGIONS[int(rig.mesh.region[top])] == f"{side}_upper_eyelid"
        assert REGIONS[int(rig.mesh.region[bottom])] == f"{side}_lower_eyelid"
    assert rig.mesh.subregions["upper_lip"][landmark_vertex(face, "upper_lip_inner")]
    assert rig.mesh.subregions["lower_lip"][landmark_vertex(face, "lower_lip_inner")]
    assert rig.mesh.n_triangles < 898


@pytest.mark.parametrize("base,side,mark,dirs", list(_cases()))
def test_each_muscle_moves_its_landmark_in_the_anatomical_direction(mp, base, side, mark, dirs):
    face, rig = mp
    name = f"{base}_{side}" if side else base
    d = rig.solve({name: 1.0}, wrinkles=False) - rig.mesh.vertices
    if mark is None:
        vertex = int(np.argmax(np.linalg.norm(d, axis=1)))
    else:
        vertex = landmark_vertex(face, mark.format(s=side))
    move = d[vertex]
    assert np.linalg.norm(move) > 0.05, f"{name} barely moves {mark}"
    for direction in dirs:
        along = float(move @ _direction(direction, side or "right"))
        assert along > 0.02, f"{name} moves {mark} {move}, not {direction}"


def test_jaw_lowers_the_chin_and_pucker_narrows_the_mouth(mp):
    face, rig = mp
    rest = rig.mesh.vertices
    chin, right, left = (landmark_vertex(face, n) for n in ("chin", "mouth_corner_right", "mouth_corner_left"))
    assert (rig.solve({"jaw_open": 1.0}) - rest)[chin, 1] < -1.0
    pucker = rig.solve({"orbicularis_oris": 1.0})
    assert pucker[left, 0] - pucker[right, 0] < 0.8 * (rest[left, 0] - rest[right, 0])



@pytest.mark.parametrize("emotion", ["happiness", "sadness", "surprise", "fear", "anger", "disgust"])
def test_six_expressions_solve_without_nan_or_inverted_triangles(mp, emotion):
    from puppeteer.face.controls import FaceState, default_space
    face, rig = mp
    state = FaceState(default_space())
    state.set(f"expression:{emotion}", 1.0)
    posed = rig.frame(state)
    assert np.all(np.isfinite(posed.vertices)) and np.all(np.isfinite(posed.normals))
    moved = np.linalg.norm(posed.vertices - rig.mesh.vertices, axis=1).max()
    assert moved > 0.2, f"{emotion} hardly moves the face"
    before = face_normals(rig.mesh.vertices, rig.mesh.triangles)
    after = face_normals(posed.vertices, rig.mesh.triangles)
    inverted = (before * after).sum(axis=1) <= 0.0
    assert not inverted.any(), f"{emotion}: {int(inverted.sum())} triangles turned over"


def test_eyelids_close(mp):
    face, rig = mp
    for side in ("right", "left"):
        top, bottom = landmark_vertex(face, f"eye_{side}_top"), landmark_vertex(face, f"eye_{side}_bottom")
        rest = np.linalg.norm(rig.mesh.vertices[top] - rig.mesh.vertices[bottom])
        closed = rig.solve({f"orbicularis_oculi_palpebralis_{side}": 1.0})
        gap = np.linalg.norm(closed[top] - closed[bottom])
        assert gap < 0.15 * rest, f"{side} eye: gap {gap:.3f} of {rest:.3f} cm"
        eye = rig.mesh.landmarks[f"eye_{side}_center"]
        assert np.linalg.norm(closed[top] - eye) > 1.2      # over the eyeball, not through it


def test_eyeballs_sit_behind_the_lids(mp):
    face, rig = mp
    for side in ("right", "left"):
        eye = rig.mesh.landmarks[f"eye_{side}_center"]
        assert np.linalg.norm(rig.mesh.vertices - eye, axis=1).min() > 1.2
        inner, outer = rig.mesh.landmarks[f"eye_{side}_inner"], rig.mesh.landmarks[f"eye_{side}_outer"]
        assert min(inner[0], outer[0]) < eye[0] < max(inner[0], outer[0])


# --- the default head through the landmark path ---------------------------------------------

def _compare(rig_a: FaceRig, rig_b: FaceRig, map_b=None) -> float:
    from puppeteer.face.controls import FaceState, default_space
    worst = 0.0
    for emotion in ("happiness", "surprise", "anger"):
        state = FaceState(default_space())
        state.set(f"expression:{emotion}", 1.0)
        a = rig_a.solve(state)
        b = rig_b.solve(state)
        b = b if map_b is None else map_b(b)
        worst = max(worst, float(np.abs(a - b).max()))
    return worst


def test_default_head_through_the_landmark_path_deforms_as_the_default_rig():
    base = default_rig(0)
    head = build_head(0)                   # the head as built, before the rig settles its lips
    ref = reference_landmarks(base.mesh)
    marks = parse_landmarks(landmark_text(ref), "<default head>")
    face = rig_face(head.vertices, head.triangles, marks, "<default head>")
    assert face.openings == ()
    assert np.array_equal(face.mesh.region, base.mesh.region)
    rebuilt = FaceRig(face.mesh, face.muscles, default_stages(face.mesh))
    assert rebuilt.controls == base.controls
    order = face.original
    assert _compare(base, rebuilt, lambda b: b[np.argsort(order)]) < 1e-6


def test_default_head_in_mm_turned_and_shuffled_as_an_obj_rigs_the_same():
    base = default_rig(0)
    head = build_head(0)
    rng = np.random.default_rng(9)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    turn = q * np.sign(np.linalg.det(q))
    shuffle = rng.permutation(base.mesh.n_vertices)
    moved = (10.0 * head.vertices @ turn.T + [30.0, -5.0, 12.0])[shuffle]
    back = np.argsort(shuffle)
    tris = back[head.triangles]
    quads_text = "\n".join(f"v {x:.12g} {y:.12g} {z:.12g}" for x, y, z in moved)
    faces = "\n".join(f"f {a + 1}/1/1 {b + 1}/1/1 {c + 1}/1/1" for a, b, c in tris[:, ::-1])  # wound inwards
    obj = parse_obj(f"# turned default head\nvt 0 0\nvn 0 0 1\n{quads_text}\n{faces}\n", "<turned>")
    ref = reference_landmarks(base.mesh)
    marks = LandmarkFile({n: tuple(10.0 * p @ turn.T + [30.0, -5.0, 12.0]) for n, p in ref.items()}, source="<turned>")
    face = rig_face(obj.vertices, obj.triangles, marks, "<turned>")
    assert face.placement.inferred_scale and abs(face.placement.scale - 0.1) < 1e-12
    rebuilt = FaceRig(face.mesh, face.muscles, default_stages(face.mesh))
    # rigged vertex i came from file vertex original[i], which is default vertex shuffle[original[i]]
    source = shuffle[face.original]
    assert np.allclose(face.mesh.vertices, head.vertices[source], atol=1e-6)
    assert _compare(base, rebuilt, lambda b: b[np.argsort(source)]) < 0.01     # 0.1 mm: rounding in the fits
