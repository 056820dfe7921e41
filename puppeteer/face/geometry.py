"""Per-frame geometry over raw arrays: face and vertex normals of an indexed triangle mesh.

Vertex normals are the area-weighted sum of the incident face normals, done as one sparse
matrix product (as trimesh does) so the cost is a handful of array operations per frame.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def face_normals(vertices: np.ndarray, triangles: np.ndarray, unit: bool = True) -> np.ndarray:
    """(M, 3) normals of the triangles; unnormalised ones have length twice the area."""
    a = vertices[triangles[:, 0]]
    n = np.cross(vertices[triangles[:, 1]] - a, vertices[triangles[:, 2]] - a)
    if unit:
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-20)
    return n


def incidence(n_vertices: int, triangles: np.ndarray) -> sp.csr_matrix:
    """(N, M) sparse matrix with a one where vertex i is a corner of triangle j."""
    m = len(triangles)
    rows = triangles.reshape(-1)
    cols = np.repeat(np.arange(m), 3)
    return sp.csr_matrix((np.ones(3 * m), (rows, cols)), shape=(n_vertices, m))


def vertex_normals(vertices: np.ndarray, triangles: np.ndarray,
                   incidence_matrix: sp.csr_matrix | None = None) -> np.ndarray:
    """(N, 3) unit vertex normals, area-weighted; pass a cached incidence matrix in hot loops."""
    if incidence_matrix is None:
        incidence_matrix = incidence(len(vertices), triangles)
    n = incidence_matrix @ face_normals(vertices, triangles, unit=False)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-20)
    return n
