"""The drawing's outline refinement (puppeteer/face/outline.py): crack-free, rounder, posed."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from puppeteer.face.geometry import vertex_normals
from puppeteer.face.outline import OutlineRefinement, _edges


def _sphere(n: int = 200, radius: float = 9.0) -> tuple[np.ndarray, np.ndarray]:
    """A coarse sphere (edges ~2 cm at radius 9), triangles wound outwards."""
    i = np.arange(n) + 0.5
    phi, theta = np.arccos(1 - 2 * i / n), np.pi * (1 + 5 ** 0.5) * i
    d = np.stack([np.cos(theta) * np.sin(phi), np.cos(phi), np.sin(theta) * np.sin(phi)], axis=1)
    tri = ConvexHull(d).simplices
    a, b, c = d[tri[:, 0]], d[tri[:, 1]], d[tri[:, 2]]
    flip = (np.cross(b - a, c - a) * (a + b + c)).sum(1) < 0
    tri[flip] = tri[flip][:, ::-1]
    return radius * d, tri


def _facing_out(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), a + b + c)


def test_a_coarse_sphere_is_drawn_rounder_without_cracks():
    v, tri = _sphere()
    plan = OutlineRefinement.plan(v, tri)
    drawn, normals = plan.refine(v, vertex_normals(v, tri))
    assert plan.n_vertices > 4 * len(v)                        # two levels over edges of ~2 cm
    edges, _, count = _edges(plan.triangles)
    assert np.all(count == 2)                                  # closed: every edge has two triangles
    assert np.all(_facing_out(drawn, plan.triangles) > 0)      # wound as before, nothing folded
    assert np.array_equal(drawn[:len(v)], v)                   # the mesh's own vertices stay
    radius = np.linalg.norm(drawn, axis=1)
    # the new vertices lie near the sphere; the chords' midpoints sag up to 0.2 cm under it
    solved = _edges(tri)[0]
    chord = np.linalg.norm(v[solved[:, 0]] + v[solved[:, 1]], axis=1) / 2
    assert 9.0 - chord.min() > 0.1
    assert np.abs(radius[len(v):] - 9.0).max() < 0.25 * (9.0 - chord.min())
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    assert np.einsum("ij,ij->i", normals, drawn / radius[:, None]).min() > 0.98


def test_short_edges_boundaries_and_creases_stay_as_they_are():
    v, tri = _sphere()
    short = OutlineRefinement.plan(v * 0.2, tri)               # edges ~0.4 cm: the face's density
    assert short.n_vertices == len(v) and np.array_equal(short.triangles, tri)
    # an open cap: its rim (boundary) edges are never split, the inner ones are
    cap = tri[(v[tri][:, :, 1] > 0).all(axis=1)]
    plan = OutlineRefinement.plan(v, cap)
    edges, _, count = _edges(cap)
    rim = {tuple(e) for e in edges[count == 1]}
    assert rim and not rim & {tuple(sorted(e)) for s in plan.splits for e in s.ends.tolist()}
    assert len(plan.splits[0].ends) > 0
    # creases: a cube's corner normals are 70.5 degrees apart, its edges stay straight
    corners = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])
    hull = ConvexHull(corners)
    faces = hull.simplices.copy()
    flip = np.einsum("ij,ij->i", hull.equations[:, :3], np.cross(corners[faces[:, 1]] - corners[faces[:, 0]],
                                                                   corners[faces[:, 2]] - corners[faces[:, 0]])) < 0
    faces[flip] = faces[flip][:, ::-1]
    assert OutlineRefinement.plan(corners, faces).n_vertices == 8
    assert OutlineRefinement.plan(corners, faces, max_angle=80.0).n_vertices > 8


def test_posed_vertices_carry_the_new_ones_with_them():
    v, tri = _sphere()
    plan = OutlineRefinement.plan(v, tri)
    n = vertex_normals(v, tri)
    rest, _ = plan.refine(v, n)
    c, s = np.cos(0.4), np.sin(0.4)
    turn = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    moved = v @ turn.T + [1.0, -2.0, 0.5]
    posed, posed_n = plan.refine(moved, n @ turn.T)
    assert np.allclose(posed, rest @ turn.T + [1.0, -2.0, 0.5])      # a rigid move (the jaw) is followed
    assert np.allclose(posed_n, plan.refine(v, n)[1] @ turn.T)
    values = np.arange(len(v), dtype=np.float64)
    carried = plan.interpolate(values)
    first = plan.splits[0].ends
    assert np.array_equal(carried[:len(v)], values)
    assert np.allclose(carried[len(v):len(v) + len(first)], values[first].mean(axis=1))


def test_the_plan_survives_its_arrays():
    v, tri = _sphere()
    plan = OutlineRefinement.plan(v, tri)
    again = OutlineRefinement.from_arrays(len(v), plan.arrays())
    n = vertex_normals(v, tri)
    assert np.array_equal(again.triangles, plan.triangles)
    assert np.allclose(again.refine(v, n)[0], plan.refine(v, n)[0])


@pytest.mark.parametrize("lod", [0])
def test_the_default_head_is_drawn_with_its_outline_refined(lod):
    from puppeteer.face.head import build_head
    mesh = build_head(lod)
    plan = OutlineRefinement.of_mesh(mesh)
    assert mesh.n_vertices <= 3200                              # what the solver moves (issue 19)
    assert plan.n_vertices > 1.5 * mesh.n_vertices              # what is drawn
    edges, _, count = _edges(plan.triangles)
    _, _, count0 = _edges(np.asarray(mesh.triangles))
    assert (count == 1).sum() == (count0 == 1).sum()            # the openings' rims unchanged, no crack
    assert np.all(count <= 2)
    drawn, _ = plan.refine(mesh.vertices, vertex_normals(mesh.vertices, mesh.triangles))
    # the cranium's outline: no drawn edge above the brows and behind the face is over 1.3 cm
    # long, where the solved mesh has edges of 2 cm and more
    length = np.linalg.norm(drawn[edges[:, 1]] - drawn[edges[:, 0]], axis=1)
    top = drawn[edges].mean(axis=1)[:, 1] > 9.0
    ends = mesh.vertices[_edges(np.asarray(mesh.triangles))[0]]
    solved = np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1)
    assert solved[ends.mean(axis=1)[:, 1] > 9.0].max() > 2.0 and length[top].max() < 1.3
