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


def _normal(a, b, c):
    return np.cross(b - a, c - a)


# A triangle with an angle over this is a "cap", its three corners nearly in a line. Where four
# points lie nearly in a line the Delaunay rule can flip an edge into a cap; one beside the
# mouth's outer ring turned over when the jaw opened. Flips never make a cap.
CAP = np.radians(150.0)


def _largest(v, p, q, r) -> float:
    return max(_angle(v[p], v[q], v[r]), _angle(v[q], v[r], v[p]), _angle(v[r], v[p], v[q]))


def delaunay_flips(vertices: np.ndarray, triangles: np.ndarray, passes: int = 8,
                   keep: np.ndarray | None = None) -> np.ndarray:
    """Return a copy of ``triangles`` with non-Delaunay edges flipped.

    ``keep`` (N,) bool marks vertices whose edges between each other must stay (edge loops).
    """
    tri = np.array(triangles, dtype=np.int64)
    v = vertices
    for _ in range(passes):
        edge_tri: dict[tuple[int, int], list[int]] = {}
        for t, (a, b, c) in enumerate(tri):
            for x, y in ((a, b), (b, c), (c, a)):
                edge_tri.setdefault((min(x, y), max(x, y)), []).append(t)
        flipped = 0
        touched = set()
        for (a, b), ts in edge_tri.items():
            if len(ts) != 2 or ts[0] in touched or ts[1] in touched:
                continue
            if keep is not None and keep[a] and keep[b]:
                continue
            t1, t2 = ts
            c = int(next(x for x in tri[t1] if x != a and x != b))
            d = int(next(x for x in tri[t2] if x != a and x != b))
            if c == d or (min(c, d), max(c, d)) in edge_tri:
                continue
            if _angle(v[c], v[a], v[b]) + _angle(v[d], v[a], v[b]) <= np.pi + 1e-9:
                continue
            if max(_largest(v, c, d, a), _largest(v, c, d, b)) > CAP:
                continue
            # orientation: in t1 the edge runs a->b or b->a; keep the winding of both triangles
            r = list(tri[t1])
            i = r.index(c)
            x, y = r[(i + 1) % 3], r[(i + 2) % 3]        # t1 = (c, x, y)
            new1, new2 = (c, x, d), (c, d, y)
            n_old = _normal(*v[list(tri[t1])]) + _normal(*v[list(tri[t2])])
            n1, n2 = _normal(*v[list(new1)]), _normal(*v[list(new2)])
            if np.dot(n1, n_old) <= 0 or np.dot(n2, n_old) <= 0:
                continue
            tri[t1], tri[t2] = new1, new2
            touched.update((t1, t2))
            flipped += 1
        if not flipped:
            break
    return tri
