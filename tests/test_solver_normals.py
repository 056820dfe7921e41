"""Vertex normals (puppeteer.face.geometry, optimised for the per-frame solve) against plain numpy."""

from __future__ import annotations

import numpy as np

from puppeteer.face import geometry, reference
from puppeteer.face.rig import FaceRig


def plain_vertex_normals(vertices, triangles):
    a, b, c = (vertices[triangles[:, i]] for i in range(3))
    face = np.cross(b - a, c - a)
    out = np.zeros_like(vertices)
    for corner in range(3):
        np.add.at(out, triangles[:, corner], face)
    length = np.linalg.norm(out, axis=1, keepdims=True)
    return np.divide(out, length, out=np.zeros_like(out), where=length > 0)


def test_vertex_normals_match_the_plain_formula_on_a_posed_mesh():
    mesh = reference.synthetic_face(20, 18)
    rig = FaceRig(mesh, reference.random_muscles(np.random.default_rng(0), mesh, 5))
    posed = rig.solve(np.full(5, 0.8))
    assert np.abs(posed - mesh.vertices).max() > 0.05
    want = plain_vertex_normals(posed, mesh.triangles)
    np.testing.assert_allclose(rig.normals(posed), want, atol=1e-12)
    np.testing.assert_allclose(geometry.vertex_normals(posed, mesh.triangles), want, atol=1e-12)
    assert np.all(want[:, 2] > 0)  # the patch faces +z, counter-clockwise from outside


def test_face_normals_unit_and_area_weighted():
    rng = np.random.default_rng(1)
    vertices = rng.normal(size=(30, 3))
    triangles = rng.integers(0, 30, (40, 3)).astype(np.int32)
    raw = geometry.face_normals(vertices, triangles, unit=False)
    a, b, c = (vertices[triangles[:, i]] for i in range(3))
    np.testing.assert_allclose(raw, np.cross(b - a, c - a), atol=1e-12)
    unit = geometry.face_normals(vertices, triangles)
    length = np.linalg.norm(raw, axis=1)
    ok = length > 1e-9
    np.testing.assert_allclose(unit[ok], raw[ok] / length[ok, None], atol=1e-12)


def test_degenerate_triangles_and_lonely_vertices_give_zero_not_nan():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [5, 5, 5]], dtype=np.float64)
    triangles = np.array([[0, 1, 2]], dtype=np.int32)  # zero area; vertex 3 in no triangle
    n = geometry.vertex_normals(vertices, triangles)
    assert np.all(np.isfinite(n)) and np.all(n == 0.0)
