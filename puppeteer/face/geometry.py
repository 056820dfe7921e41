"""Per-frame geometry over raw arrays: face and vertex normals of an indexed triangle mesh, and
the mesh's boundary (the edges only one triangle has: the rims of its openings).

Vertex normals are the area-weighted sum of the incident face normals, done as one sparse
matrix product (as trimesh does) so the cost is a handful of array operations per frame.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def boundary_edges(triangles: np.ndarray) -> np.ndarray:
    """(E, 2) int64 vertex pairs (lower index first, rows in lexicographic order) of the edges
    that only one triangle has.

    Every renderer, lid and lip stage of a face asks this of the same mesh when it is made;
    each edge is counted as one int64 key (``low * n + high``, which sorts as the pair does)
    instead of ``np.unique(axis=0)`` over the pairs, a sort of row records several times slower.
    """
    tris = np.asarray(triangles, dtype=np.int64)
    if len(tris) == 0:
        return np.zeros((0, 2), np.int64)
    edges = np.sort(tris[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    n = int(edges.max()) + 1
    keys, counts = np.unique(edges[:, 0] * n + edges[:, 1], return_counts=True)
    once = keys[counts == 1]
    return np.stack([once // n, once % n], axis=1)


def boundary_vertices(triangles: np.ndarray, n_vertices: int) -> np.ndarray:
    """(N,) bool: the vertex is on an edge that only one triangle has (an opening's rim)."""
    out = np.zeros(n_vertices, dtype=bool)
    out[boundary_edges(triangles).ravel()] = True
    return out


def corner_index(triangles: np.ndarray) -> np.ndarray:
    """(3, M) C-contiguous intp ``triangles.T``: the gather index ``face_normals`` needs, kept by
    callers in hot loops (``take`` would otherwise convert the index on every call)."""
    return np.ascontiguousarray(np.asarray(triangles).T, dtype=np.intp)


def face_normals(vertices: np.ndarray, triangles: np.ndarray, unit: bool = True,
                 corners: np.ndarray | None = None) -> np.ndarray:
    """(M, 3) normals of the triangles; unnormalised ones have length twice the area.

    Coordinates are gathered as (3, 3, M) planes in one ``take`` and the cross product is written
    out per component: about three times faster than fancy indexing plus ``np.cross`` per frame.
    ``corners`` is ``corner_index(triangles)`` when the caller keeps it.
    """
    index = triangles.T if corners is None else corners
    g = np.ascontiguousarray(vertices.T).take(index, axis=1)          # (coordinate, corner, M)
    g[:, 1:] -= g[:, :1]                 # the two edges from corner 0, in place (fewer bytes)
    e1, e2 = g[:, 1], g[:, 2]
    n = np.empty((len(triangles), 3), dtype=np.result_type(vertices.dtype, np.float32))
    np.subtract(e1[1] * e2[2], e1[2] * e2[1], out=n[:, 0])
    np.subtract(e1[2] * e2[0], e1[0] * e2[2], out=n[:, 1])
    np.subtract(e1[0] * e2[1], e1[1] * e2[0], out=n[:, 2])
    if unit:
        _normalise(n)
    return n


def normalise(n: np.ndarray) -> np.ndarray:
    """Scale the rows of ``n`` (M, 3) to unit length in place and return it (zero rows stay zero)."""
    return _normalise(n)


def _normalise(n: np.ndarray) -> np.ndarray:
    """Scale the rows of ``n`` to unit length in place (zero rows stay zero).

    The squared lengths as the squares summed column by column: einsum over rows of three is
    slower than three strided additions."""
    squares = n * n
    length = squares[:, 0] + squares[:, 1]
    length += squares[:, 2]
    np.maximum(length, 1e-40, out=length)
    np.sqrt(length, out=length)
    np.divide(1.0, length, out=length)
    n *= length[:, None]
    return n


def incidence(n_vertices: int, triangles: np.ndarray) -> sp.csr_matrix:
    """(N, M) sparse matrix with a one where vertex i is a corner of triangle j."""
    m = len(triangles)
    rows = triangles.reshape(-1)
    cols = np.repeat(np.arange(m), 3)
    return sp.csr_matrix((np.ones(3 * m), (rows, cols)), shape=(n_vertices, m))


def vertex_normals(vertices: np.ndarray, triangles: np.ndarray,
                   incidence_matrix: sp.csr_matrix | None = None, corners: np.ndarray | None = None) -> np.ndarray:
    """(N, 3) unit vertex normals, area-weighted; pass a cached incidence matrix (and
    ``corner_index(triangles)``) in hot loops."""
    if incidence_matrix is None:
        incidence_matrix = incidence(len(vertices), triangles)
    return _normalise(incidence_matrix @ face_normals(vertices, triangles, unit=False, corners=corners))


def corner_normals(vertices: np.ndarray, triangles: np.ndarray, normals: np.ndarray,
                   facets: np.ndarray) -> np.ndarray:
    """(M, 3, 3) unit normal at each triangle corner: the vertex normal blended towards the
    triangle's own normal by the vertex's facet weight (0..1).

    This is the wrinkle shading fix of paper 4 (puppeteer/face/wrinkles.py): a corner with weight 1
    takes its triangle's normal, so the crease at a wrinkle's inner foot stays visible; with
    weight 0 it is the smooth vertex normal. skin.frag blends the same way per pixel.
    """
    own = face_normals(vertices, triangles)[:, None, :]
    w = np.asarray(facets, dtype=np.float64)[triangles][:, :, None]
    blend = normals[triangles] * (1.0 - w) + own * w
    return _normalise(blend.reshape(-1, 3)).reshape(len(triangles), 3, 3)
