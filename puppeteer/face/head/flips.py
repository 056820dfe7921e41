"""Improve a triangulation on the surface by edge flips (the 3D Delaunay criterion).

The head is triangulated in ray-direction space, where the nose sides and other surfaces that
run along the rays are squeezed; the triangles there come out long and thin on the surface, and
per-vertex shading shows them as streaks. Flipping every edge whose two opposite angles add up
to more than pi (measured on the surface) until none is left gives the surface its Delaunay
triangulation locally; a flip is only made when both new triangles keep facing outwards, neither
is a cap (see CAP) and no edge is duplicated, so the topology (openings included) stays as it was.
"""

from __future__ import annotations

import numpy as np


def _angle(p, a, b):
    u, v = a - p, b - p
    c = np.dot(u, v) / max(np.linalg.norm(u) * np.linalg.norm(v), 1e-20)
    return np.arccos(np.clip(c, -1.0, 1.0))


# A triangle with an angle over this is a "cap", its three corners nearly in a line. Where four
# points lie nearly in a line the Delaunay rule can flip an edge into a cap; one beside the
# mouth's outer ring turned over when the jaw opened. Flips never make a cap.
CAP = np.radians(150.0)


def _largest(v, p, q, r) -> float:
    return max(_angle(v[p], v[q], v[r]), _angle(v[q], v[r], v[p]), _angle(v[r], v[p], v[q]))


def _angles(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n,) angles at the points p between a and b, all (n, 3): ``_angle`` for many at once."""
    u, w = a - p, b - p
    c = np.einsum("ij,ij->i", u, w) / np.maximum(np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1), 1e-20)
    return np.arccos(np.clip(c, -1.0, 1.0))


def _edge_triangles(tri: np.ndarray) -> dict[tuple[int, int], list[int]]:
    """Each edge (smaller index first) and the triangles that use it, in triangle order."""
    edge_tri: dict[tuple[int, int], list[int]] = {}
    for t, (a, b, c) in enumerate(tri.tolist()):
        for x, y in ((a, b), (b, c), (c, a)):
            edge_tri.setdefault((min(x, y), max(x, y)), []).append(t)
    return edge_tri


def delaunay_flips(vertices: np.ndarray, triangles: np.ndarray, passes: int = 8,
                   keep: np.ndarray | None = None) -> np.ndarray:
    """Return a copy of ``triangles`` with non-Delaunay edges flipped.

    ``keep`` (N,) bool marks vertices whose edges between each other must stay (edge loops).
    Within a pass an edge is only flipped when neither of its triangles was flipped earlier in
    the pass, so every test of the pass sees the triangles as the pass found them: the tests
    are made for all the pass's edges at once, and the flips then taken in edge order.
    """
    tri = np.array(triangles, dtype=np.int64)
    v = vertices
    for _ in range(passes):
        edge_tri = _edge_triangles(tri)
        rows = tri.tolist()
        cand = []                       # (t1, t2, a, b, c, d, x, y) of each edge that may flip
        for (a, b), ts in edge_tri.items():
            if len(ts) != 2:
                continue
            if keep is not None and keep[a] and keep[b]:
                continue
            t1, t2 = ts
            r = rows[t1]
            c = next(z for z in r if z != a and z != b)
            d = next(z for z in rows[t2] if z != a and z != b)
            if c == d or (min(c, d), max(c, d)) in edge_tri:
                continue
            i = r.index(c)
            cand.append((t1, t2, a, b, c, d, r[(i + 1) % 3], r[(i + 2) % 3]))   # t1 = (c, x, y)
        if not cand:
            break
        t1s, t2s, a_, b_, c_, d_, x_, y_ = (np.array(col, dtype=np.int64) for col in zip(*cand))
        va, vb, vc, vd = v[a_], v[b_], v[c_], v[d_]
        delaunay = _angles(vc, va, vb) + _angles(vd, va, vb) > np.pi + 1e-9
        # the largest angle of each new triangle (c, d, a) and (c, d, b)
        largest = np.maximum.reduce([_angles(vc, vd, va), _angles(vd, va, vc), _angles(va, vc, vd),
                                     _angles(vc, vd, vb), _angles(vd, vb, vc), _angles(vb, vc, vd)])
        n_old = _normals(v, tri[t1s]) + _normals(v, tri[t2s])
        n1 = _normals(v, np.stack([c_, x_, d_], axis=1))
        n2 = _normals(v, np.stack([c_, d_, y_], axis=1))
        ok = (delaunay & (largest <= CAP) & (np.einsum("ij,ij->i", n1, n_old) > 0)
              & (np.einsum("ij,ij->i", n2, n_old) > 0))
        flipped = 0
        touched: set[int] = set()
        for k in np.flatnonzero(ok).tolist():
            t1, t2, _a, _b, c, d, x, y = cand[k]
            if t1 in touched or t2 in touched:
                continue
            tri[t1], tri[t2] = (c, x, d), (c, d, y)
            touched.update((t1, t2))
            flipped += 1
        if not flipped:
            break
    return tri


def _normals(v: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """(n, 3) unnormalised normals of the triangles (n, 3): ``_normal`` for many at once."""
    a, b, c = v[tri[:, 0]], v[tri[:, 1]], v[tri[:, 2]]
    return np.cross(b - a, c - a)


def _faces_out(v, tri, centre) -> bool:
    a, b, c = v[list(tri)]
    return float(np.dot(np.cross(b - a, c - a), (a + b + c) / 3 - centre)) > 0


def _all_face_out(v: np.ndarray, tri: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """(T,) ``_faces_out`` of every triangle at once."""
    a, b, c = v[tri[:, 0]], v[tri[:, 1]], v[tri[:, 2]]
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), (a + b + c) / 3 - centre) > 0


def _try_flip(v, tri, edge_tri, t1, x, y, centre, keep, touched) -> bool:
    """Flip the edge x-y of triangle t1 if both new triangles face outwards and neither is a cap."""
    if keep is not None and keep[x] and keep[y]:
        return False
    ts = edge_tri.get((min(x, y), max(x, y)), [])
    if len(ts) != 2 or ts[0] in touched or ts[1] in touched:
        return False
    t2 = ts[0] if ts[1] == t1 else ts[1]
    r = list(tri[t1])
    c = int(next(z for z in r if z != x and z != y))
    d = int(next(z for z in tri[t2] if z != x and z != y))
    if c == d or (min(c, d), max(c, d)) in edge_tri:
        return False
    i = r.index(c)
    x, y = r[(i + 1) % 3], r[(i + 2) % 3]                  # t1 = (c, x, y) in its winding
    new1, new2 = (c, x, d), (c, d, y)
    if not (_faces_out(v, new1, centre) and _faces_out(v, new2, centre)):
        return False
    if max(_largest(v, c, d, x), _largest(v, c, d, y)) > CAP:
        return False
    tri[t1], tri[t2] = new1, new2
    touched.update((t1, t2))
    return True


def unfold(vertices: np.ndarray, triangles: np.ndarray, centre: np.ndarray, passes: int = 8,
           keep: np.ndarray | None = None) -> np.ndarray:
    """Flip edges of triangles that face away from the head centre until they face outwards.

    The head is star-shaped about ``centre``, so every triangle of its surface faces away from
    it; one that does not is folded over. The strips zipped between a loop and the rest of the
    mesh (build.py _stitch) can leave such a triangle where the samples happen to fall badly
    beside a loop (a thin triangle on a steep slope: the temple beside the outer canthus, the
    nose side above the inner one). An edge of the folded triangle is flipped when both new
    triangles face outwards and neither is a cap, as in ``delaunay_flips``; when no edge of it
    can be, an edge of a neighbour is, so that the next pass finds a flip (a vertex with only
    three triangles round it, one of them folded, has no flip of its own). The topology stays.
    """
    tri = np.array(triangles, dtype=np.int64)
    v = vertices
    for _ in range(passes):
        edge_tri = _edge_triangles(tri)
        bad = np.flatnonzero(~_all_face_out(v, tri, centre)).tolist()
        if not bad:
            break
        touched: set[int] = set()
        for t1 in bad:
            if t1 in touched:
                continue
            r = [int(z) for z in tri[t1]]
            edges = [(r[i], r[(i + 1) % 3]) for i in range(3)]
            if any(_try_flip(v, tri, edge_tri, t1, x, y, centre, keep, touched) for x, y in edges):
                continue
            done = False
            for x, y in edges:
                for t2 in edge_tri.get((min(x, y), max(x, y)), []):
                    if t2 == t1 or done:
                        continue
                    q = [int(z) for z in tri[t2]]
                    for i in range(3):
                        a, b = q[i], q[(i + 1) % 3]
                        if {a, b} != {x, y} and _try_flip(v, tri, edge_tri, t2, a, b, centre, keep, touched):
                            done = True
                            break
            if done:
                # the flipped neighbour's edges are stale in edge_tri: leave the rest to the next pass
                break
    return tri
