"""The procedural default head: size, topology, symmetry, regions, openings, levels of detail."""

from collections import defaultdict

import numpy as np
import pytest
from scipy.spatial import cKDTree

from puppeteer import resources
from puppeteer.face.head import head_params
from puppeteer.face.head.build import build
from puppeteer.face.head.shape import HeadShape
from puppeteer.face.mesh import REGIONS


def edges_with_counts(tri):
    e = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0, return_counts=True)


def boundary_loops(tri):
    edges, counts = edges_with_counts(tri)
    adj = defaultdict(list)
    for a, b in edges[counts == 1]:
        adj[a].append(b)
        adj[b].append(a)
    seen, loops = set(), []
    for v in adj:
        if v in seen:
            continue
        comp, stack = [], [v]
        while stack:
            x = stack.pop()
            if x not in seen:
                seen.add(x)
                comp.append(x)
                stack += adj[x]
        loops.append(np.array(comp))
    return loops, adj


def test_density_is_the_papers(head):
    assert 2200 <= head.n_vertices <= 3000
    assert 4200 <= head.n_triangles <= 5800


def test_closed_manifold_with_three_openings(head):
    edges, counts = edges_with_counts(head.triangles)
    assert counts.max() == 2                       # no edge shared by three triangles
    loops, adj = boundary_loops(head.triangles)
    assert len(loops) == 3                         # two eye openings and the lip seam
    assert all(len(n) == 2 for n in adj.values())  # each opening is a simple loop
    centres = sorted(head.vertices[loop].mean(axis=0)[1] for loop in loops)
    mouth_y = head.landmarks["upper_lip_inner"][1]
    assert abs(centres[0] - mouth_y) < 0.5         # the lowest opening is the mouth
    v = head.vertices
    t = head.triangles
    volume = np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum() / 6
    assert 2500 < volume < 7000                    # outward winding, a head-sized volume (cm^3)


def test_mirror_symmetric(head):
    v = head.vertices
    d, _ = cKDTree(v).query(v * [-1, 1, 1])
    assert d.max() < 1e-9
    assert np.all(np.abs(v[:, 0]) > 1e-6)          # no vertex on the midline


def test_regions_ordered_and_described(head):
    assert np.all(np.diff(head.region) >= 0)
    ranges = head.region_ranges
    assert list(ranges) == list(REGIONS.values())
    for name, (first, last) in ranges.items():
        assert last - first >= 20, name
    text = resources.config_path("face", "regions.txt").read_text()
    body = "".join(line + "\n" for line in text.splitlines() if not line.startswith("#"))
    assert body == head.description()


def test_regions_lie_where_the_paper_puts_them(head):
    v = head.vertices
    def centre(name):
        first, last = head.region_ranges[name]
        return v[first:last + 1].mean(axis=0)
    for side, sign in (("right", -1), ("left", 1)):
        assert np.all(np.sign(v[slice(*np.array(head.region_ranges[f"{side}_middle_face"]) + [0, 1]), 0]) == sign)
        lower, middle = centre(f"{side}_lower_face"), centre(f"{side}_middle_face")
        upper_lid, lower_lid = centre(f"{side}_upper_eyelid"), centre(f"{side}_lower_eyelid")
        upper = centre(f"{side}_upper_face")
        assert lower[1] < middle[1] < lower_lid[1] < upper_lid[1] < upper[1]
    brows = v[head.subregions["eyebrows"]]
    upper_face = np.isin(head.region, [5, 10])
    assert np.all(upper_face[head.subregions["eyebrows"]]) and len(brows) > 30
    assert np.all(np.isin(head.region[head.subregions["lower_lip"]], [1, 6]))
    assert np.all(np.isin(head.region[head.subregions["upper_lip"]], [2, 7]))


def test_eye_openings_hold_eyeballs(head):
    radius = head_params()["eyes"]["radius"]
    for side in ("right", "left"):
        c = head.landmarks[f"eye_{side}_center"]
        d = np.linalg.norm(head.vertices - c, axis=1)
        assert d.min() > radius                        # nothing cuts into the eyeball
        loops, _ = boundary_loops(head.triangles)
        margin = min(loops, key=lambda loop: np.linalg.norm(head.vertices[loop].mean(0)[:2] - c[:2]))
        # the lid margin lies close around the eyeball (lids wrap it)
        assert np.median(d[margin]) < radius + 0.3


def test_lip_seam_is_two_surfaces(head):
    loops, _ = boundary_loops(head.triangles)
    mouth = min(loops, key=lambda loop: head.vertices[loop].mean(0)[1])
    upper = mouth[np.isin(head.region[mouth], [2, 7])]
    lower = mouth[np.isin(head.region[mouth], [1, 6])]
    assert len(upper) >= 10 and len(lower) >= 10       # separate vertices above and below
    # closed at rest: each upper seam vertex has a lower one within the rest parting
    d, _ = cKDTree(head.vertices[lower]).query(head.vertices[upper])
    assert np.median(d) < 0.15


def same_mesh(a, b) -> None:
    """Every array of two FaceMeshes equal (what the disk cache stores, see face/head/__init__.py)."""
    assert a.lod == b.lod
    for name in ("vertices", "triangles", "region", "tint"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    for field in ("subregions", "landmarks", "outline"):
        x, y = getattr(a, field), getattr(b, field)
        assert x.keys() == y.keys(), field
        for k in x:
            assert np.array_equal(x[k], y[k]), f"{field}[{k}]"


def test_deterministic_and_cache_faithful(head):
    # one fresh build (the slow part of this suite's head: ~20 s of CPU) against the session's
    # head, which came from the disk cache of an earlier run or was itself built fresh
    same_mesh(build(head_params(), 0), head)


def test_the_cache_file_round_trips_every_array(head, tmp_path):
    from puppeteer.face.head import _load, _save
    _save(head, tmp_path / "head.npz")
    same_mesh(_load(tmp_path / "head.npz"), head)


@pytest.mark.parametrize("lod,low,high", [(1, 9000, 12000)])
def test_level_of_detail_is_the_same_face(head, lod, low, high):
    from puppeteer.face.head import build_head
    big = build_head(lod)
    assert low <= big.n_vertices <= high
    assert len(boundary_loops(big.triangles)[0]) == 3
    # every original vertex is still there, and the new ones lie on the same head surface
    d, _ = cKDTree(big.vertices).query(head.vertices)
    assert d.max() < 1e-9
    shape = HeadShape(head_params())
    v = big.vertices[np.abs(big.vertices[:, 1] - head.landmarks["upper_lip_inner"][1]) > 0.8]
    # each vertex is on the head's implicit surface, or (lid and lip loops) on the face height field
    on_surface = np.abs(shape.field(v)) < 1e-3
    on_face = np.abs(v[:, 2] - shape.face_height(v[:, 0], v[:, 1])) < 1e-6
    assert np.all(on_surface | on_face)
    assert np.median(np.abs(shape.field(big.vertices))) < 1e-4


def triangle_normals(mesh):
    v, t = mesh.vertices, mesh.triangles
    return np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]]), v[t].mean(axis=1)


def min_angles(mesh):
    """(T,) smallest corner angle of every triangle, in degrees (on the surface, in 3D)."""
    p = mesh.vertices[mesh.triangles]
    out = []
    for i in range(3):
        u, w = p[:, (i + 1) % 3] - p[:, i], p[:, (i + 2) % 3] - p[:, i]
        cos = (u * w).sum(1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        out.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return np.min(out, axis=0)


def near_mouth(mesh, centroids):
    """Triangles on the lips and the skin around them (the mouth rings and their stitching)."""
    ys = head_params()["mouth"]["centre_y"]
    return (np.abs(centroids[:, 0]) < 4.5) & (np.abs(centroids[:, 1] - ys) < 1.8) & (centroids[:, 2] > 0)


@pytest.mark.parametrize("lod", [0, 1])
def test_every_triangle_is_wound_outwards(lod):
    """One orientation throughout, and it is the outward one.

    Consistency: in an oriented manifold every inner edge is used once in each direction, so no
    directed edge may occur twice (a triangle wound against its neighbour repeats the shared
    edge's direction) and every edge used twice must be used both ways. Outward: the signed
    volume is positive. Facing out: around the mouth the face is a height field over the front
    plane (closing the seam only shifts y monotonically), so every triangle there faces +z; and
    the head is star-shaped about its centre, so a triangle facing away from the centre is
    folded over even if its winding agrees with its neighbours'. That holds for every triangle
    at both levels (the upper lids above the inner canthi once folded there, see shape.py
    _soft_cap and build.py _eye_grid).
    """
    from puppeteer.face.head import build_head
    mesh = build_head(lod)
    t = mesh.triangles
    directed = np.vstack([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    pairs, counts = np.unique(directed, axis=0, return_counts=True)
    assert counts.max() == 1
    undirected, both = np.unique(np.sort(pairs, axis=1), axis=0, return_counts=True)
    edges, uses = edges_with_counts(t)
    assert np.array_equal(undirected, edges) and np.array_equal(both, uses)
    v = mesh.vertices
    volume = np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum() / 6
    assert volume > 0
    normals, centroids = triangle_normals(mesh)
    mouth = near_mouth(mesh, centroids)
    assert mouth.sum() > 300 * 4 ** lod / 2
    assert np.all(normals[mouth, 2] > 0)
    facing = np.einsum("ij,ij->i", normals, centroids - np.array(head_params()["volume"]["centre"])) > 0
    assert np.all(facing)


# Smallest corner angle allowed at the mouth corners. A triangle whose smallest angle is a is
# at least 1 / sin(a) times as long as it is high (10 degrees: under 6); the Poisson-sampled
# front of the face has about 1 % of its triangles below 12 degrees, and the slivers that drew a
# dark line past each corner had 1.8 degrees (0.3 at level of detail 1).
MIN_CORNER_ANGLE = 10.0


@pytest.mark.parametrize("lod", [0, 1])
def test_no_slivers_at_the_mouth_corners(lod):
    from puppeteer.face.head import build_head
    mesh = build_head(lod)
    _, centroids = triangle_normals(mesh)
    angle = min_angles(mesh)
    for side in ("right", "left"):
        near = np.linalg.norm(centroids - mesh.landmarks[f"mouth_corner_{side}"], axis=1) < 1.0
        assert near.sum() >= 20
        assert angle[near].min() > MIN_CORNER_ANGLE, side


def neighbour_angles(mesh):
    """(E, 2) vertex pairs of the inner edges and (E,) angles (degrees) between the normals of
    the two triangles on each."""
    v, t = mesh.vertices, mesh.triangles
    n = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    e = np.sort(np.vstack([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    owner = np.tile(np.arange(len(t)), 3)
    order = np.lexsort((e[:, 1], e[:, 0]))
    e, owner = e[order], owner[order]
    same = np.all(e[1:] == e[:-1], axis=1)
    a, b = owner[:-1][same], owner[1:][same]
    return e[:-1][same], np.degrees(np.arccos(np.clip((n[a] * n[b]).sum(axis=1), -1, 1)))


# Largest angle between the normals of neighbouring triangles on the front of the face, away
# from the lips. Beyond a right angle a surface does not curve, it folds back on itself; the
# tightest curves the face is authored with (nose tip and alae, the philtrum's foot) come to
# under 65 degrees at either level, and the lid fold above the inner canthi reached 143 degrees
# at level 0 and 179 at level 1. The lips are left out: the vermilion border and the closed
# seam are creases by design (their own tests above); the lid margins are openings, no pair.
MAX_NEIGHBOUR_ANGLE = 80.0


@pytest.mark.parametrize("lod", [0, 1])
def test_no_folds_on_the_face_front(lod):
    from puppeteer.face.head import build_head
    mesh = build_head(lod)
    edges, angle = neighbour_angles(mesh)
    mid = mesh.vertices[edges].mean(axis=1)
    face = head_params()["face"]
    lips = mesh.subregions["upper_lip"] | mesh.subregions["lower_lip"]
    front = (mid[:, 2] > 0) & (mid[:, 1] > face["bottom"]) & (mid[:, 1] < face["top"]) & ~lips[edges].any(axis=1)
    assert front.sum() > 5000 * 4 ** lod
    worst = np.argmax(np.where(front, angle, 0))
    assert angle[worst] < MAX_NEIGHBOUR_ANGLE, mid[worst]
    # the inner upper lids, where the fold was, curve gently
    eyes = front & (np.abs(np.abs(mid[:, 0]) - 2.45) < 0.6) & (np.abs(mid[:, 1] - 3.4) < 0.6)
    assert eyes.sum() > 50 and angle[eyes].max() < 60.0


def test_processes_that_find_the_cache_empty_build_the_head_once(tmp_path, monkeypatch, egg):
    # Two builders at once against an empty cache (two threads, each with its own open lock
    # file, so the flock conflicts as between processes): the first builds and saves while the
    # second waits on the lock, then loads the first one's file instead of building again.
    import threading
    import time

    from puppeteer.face import head as head_package
    from puppeteer.face.head import build as build_module
    monkeypatch.setenv("PUPPETEER_CACHE", str(tmp_path))
    builds = []

    def slow_build(params, lod):
        builds.append(lod)
        time.sleep(0.3)                  # long enough for the other thread to reach the lock
        return egg

    monkeypatch.setattr(build_module, "build", slow_build)
    got = []
    threads = [threading.Thread(target=lambda: got.append(head_package.build_head.__wrapped__(0))) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(30)
    assert builds == [0] and len(got) == 2
    same_mesh(got[0], egg)
    same_mesh(got[1], egg)
    assert [p.suffix for p in tmp_path.iterdir() if p.suffix == ".npz"] == [".npz"]
