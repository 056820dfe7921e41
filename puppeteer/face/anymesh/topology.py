"""Checks that an imported mesh is a surface the rig can deform, and its winding made consistent.

The solver and the renderer need an indexed, edge-manifold surface without degenerate triangles,
wound counter-clockwise seen from outside (the face normals point out of the face). An OBJ can
fail that in ways a user cannot see in a viewer, so each is one UserError line: a triangle
repeating a vertex or with no area, an edge shared by more than two triangles, a surface that
cannot be oriented. Vertices no triangle uses are dropped (they would have no normal); the map
back to the file's numbering is kept.
"""

from __future__ import annotations

from collections import deque
from typing import NamedTuple

import numpy as np

from puppeteer.errors import UserError

#: a triangle with less area than this share of the mean triangle area is degenerate
DEGENERATE_SHARE = 1e-9


class Surface(NamedTuple):
    """Compacted positions, consistently wound triangles and, per vertex, its index in the file."""

    vertices: np.ndarray
    triangles: np.ndarray
    original: np.ndarray


def edges_of(triangles: np.ndarray) -> np.ndarray:
    """(3M, 2) the directed edges a->b, b->c, c->a of every triangle."""
    t = np.asarray(triangles, dtype=np.int64)
    return t[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)


def check_triangles(vertices: np.ndarray, triangles: np.ndarray, source: str) -> None:
    t = np.asarray(triangles, dtype=np.int64)
    repeated = (t[:, 0] == t[:, 1]) | (t[:, 1] == t[:, 2]) | (t[:, 0] == t[:, 2])
    if repeated.any():
        i = int(np.flatnonzero(repeated)[0])
        raise UserError(f"{source}: degenerate input: triangle {i} uses vertex {int(np.bincount(t[i]).argmax()) + 1} "
                        f"twice ({', '.join(str(int(v) + 1) for v in t[i])}, 1-based)")
    p = np.asarray(vertices)[t]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    flat = area <= DEGENERATE_SHARE * max(float(area.mean()), 1e-300)
    if flat.any():
        i = int(np.flatnonzero(flat)[0])
        raise UserError(f"{source}: degenerate input: {int(flat.sum())} triangle(s) with no area, the first "
                        f"with vertices {', '.join(str(int(v) + 1) for v in t[i])} (1-based)")
    undirected = np.sort(edges_of(t), axis=1)
    unique, counts = np.unique(undirected, axis=0, return_counts=True)
    if (counts > 2).any():
        a, b = unique[np.argmax(counts)]
        raise UserError(f"{source}: non-manifold input: the edge between vertices {a + 1} and {b + 1} (1-based) "
                        f"is shared by {int(counts.max())} triangles; a surface edge has at most 2")


def orient(triangles: np.ndarray, source: str) -> np.ndarray:
    """Triangles flipped so that every pair sharing an edge runs it in opposite directions."""
    t = np.array(triangles, dtype=np.int64)
    m = len(t)
    undirected = np.sort(edges_of(t), axis=1)
    _, inverse = np.unique(undirected, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    owners: dict[int, list[int]] = {}
    for slot, e in enumerate(inverse):
        owners.setdefault(int(e), []).append(slot)
    flipped = np.zeros(m, dtype=bool)
    seen = np.zeros(m, dtype=bool)
    directed = edges_of(t)
    for start in range(m):
        if seen[start]:
            continue
        seen[start] = True
        queue = deque([start])
        while queue:
            f = queue.popleft()
            for k in range(3):
                slot = 3 * f + k
                for other in owners[int(inverse[slot])]:
                    g = other // 3
                    if g == f:
                        continue
                    same = directed[slot][0] == directed[other][0]     # same direction, before flips
                    want = flipped[f] ^ bool(same)
                    if not seen[g]:
                        seen[g], flipped[g] = True, want
                        queue.append(g)
                    elif flipped[g] != want:
                        raise UserError(f"{source}: non-manifold input: the surface cannot be oriented "
                                        "(a Moebius-like band of triangles); the rig needs a two-sided surface")
    t[flipped] = t[flipped][:, ::-1]
    return t


def outward(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Triangles turned so that their normals point away from the vertices' centroid on the whole.

    The flux sum of (centroid of triangle - centroid of mesh) . normal is three times the enclosed
    volume for a closed head, and positive for a face mask wound outwards too (the mask's
    centroid lies behind its front and inside its rim), so its sign tells the winding either way.
    """
    v = np.asarray(vertices, dtype=np.float64)
    p = v[triangles]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    flux = float(((p.mean(axis=1) - v.mean(axis=0)) * normal).sum())
    return triangles if flux >= 0.0 else triangles[:, ::-1].copy()


def surface(vertices: np.ndarray, triangles: np.ndarray, source: str) -> Surface:
    """The checked, compacted and consistently wound surface (``outward`` is applied later, once
    the face's frame is known)."""
    check_triangles(vertices, triangles, source)
    used = np.zeros(len(vertices), dtype=bool)
    used[np.asarray(triangles).reshape(-1)] = True
    original = np.flatnonzero(used)
    rank = np.full(len(vertices), -1, dtype=np.int64)
    rank[original] = np.arange(len(original))
    return Surface(np.asarray(vertices, np.float64)[original], orient(rank[triangles], source), original)
