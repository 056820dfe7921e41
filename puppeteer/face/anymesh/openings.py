"""The eye and mouth openings of an imported mesh, cut along the landmark contours if closed.

The lid model turns the lid margins (boundary vertices in the eyelid regions) and the lip
surface keeps a seam (boundary vertices on the lips), so a rig needs open eyes and a mouth with
a parting. Many face meshes (the MediaPipe mask among them) are closed there: a strip of
triangles joins the upper and lower lid margins and the inner lip lines. This module cuts it:

- each contour is the chain of shortest mesh-edge paths through its landmarks: an eye runs
  outer corner -> top -> inner corner (the upper margin), then inner corner -> bottom -> outer
  corner (the lower margin), the mouth corner -> upper lip inner -> other corner, then back
  through the lower lip inner. The lower chain is searched with the upper chain's inner
  vertices removed, so the two margins never share a vertex between the corners;
- the triangles are split into the parts the contour's edges separate; every part but the
  largest is inside a contour and is removed, which opens it. A contour that does not enclose
  anything (the landmarks on one line) or that would remove more than ``MAX_CUT`` of the surface
  is a UserError.

An opening that already exists (both middle landmarks on a boundary edge) is left alone. The
margins found are returned (upper and lower vertex lists per opening) for the region transfer,
which puts them in the lids and lips whatever the warped default head says.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, dijkstra

from puppeteer.errors import UserError
from puppeteer.face.anymesh.topology import edges_of
from puppeteer.face.geometry import boundary_vertices

MAX_CUT = 0.08          # share of the surface area an opening may remove
OPENINGS = {
    "eye_right": ("eye_right_outer", "eye_right_top", "eye_right_inner", "eye_right_bottom"),
    "eye_left": ("eye_left_outer", "eye_left_top", "eye_left_inner", "eye_left_bottom"),
    "mouth": ("mouth_corner_right", "upper_lip_inner", "mouth_corner_left", "lower_lip_inner"),
}


class Opening(NamedTuple):
    """One opening: its name, upper and lower margin vertices (corner to corner; empty when the
    opening was there already) and whether it was cut."""

    name: str
    upper: np.ndarray
    lower: np.ndarray
    cut: bool


def _graph(vertices: np.ndarray, triangles: np.ndarray) -> sp.csr_matrix:
    e = np.unique(np.sort(edges_of(triangles), axis=1), axis=0)
    w = np.linalg.norm(vertices[e[:, 0]] - vertices[e[:, 1]], axis=1)
    n = len(vertices)
    g = sp.coo_matrix((np.r_[w, w], (np.r_[e[:, 0], e[:, 1]], np.r_[e[:, 1], e[:, 0]])), shape=(n, n))
    return g.tocsr()


def _path(graph: sp.csr_matrix, a: int, b: int, where: str) -> list[int]:
    dist, pred = dijkstra(graph, indices=a, return_predecessors=True)
    if not np.isfinite(dist[b]):
        raise UserError(f"cannot trace the {where}: its landmarks are not connected on the mesh")
    path = [b]
    while path[-1] != a:
        path.append(int(pred[path[-1]]))
    return path[::-1]


def _without(graph: sp.csr_matrix, drop: list[int]) -> sp.csr_matrix:
    keep = np.ones(graph.shape[0])
    keep[drop] = 0.0
    d = sp.diags(keep)
    return (d @ graph @ d).tocsr()


def trace(vertices: np.ndarray, triangles: np.ndarray, corners: tuple[int, int, int, int],
          where: str) -> tuple[list[int], list[int]]:
    """Upper and lower margin vertex lists, each from the first corner to the second."""
    c0, top, c1, bottom = corners
    graph = _graph(vertices, triangles)
    upper = _path(graph, c0, top, where)[:-1] + _path(graph, top, c1, where)
    inner = upper[1:-1]
    lower_graph = _without(graph, inner)
    lower = _path(lower_graph, c0, bottom, where)[:-1] + _path(lower_graph, bottom, c1, where)
    if len(set(lower[1:-1])) != len(lower) - 2 or len(set(upper)) != len(upper):
        raise UserError(f"cannot trace the {where}: its contour crosses itself; check its landmarks")
    return upper, lower


def _enclosed(triangles: np.ndarray, loop_edges: set[tuple[int, int]]) -> np.ndarray:
    """(M,) bool: triangles in a part cut off from the largest by the loop's edges."""
    directed = edges_of(triangles)
    key = np.sort(directed, axis=1)
    m = len(triangles)
    owner = np.repeat(np.arange(m), 3)
    _, inverse = np.unique(key, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    cut = np.array([(int(a), int(b)) in loop_edges for a, b in key])
    order = np.argsort(inverse, kind="stable")
    inv_sorted, own_sorted, cut_sorted = inverse[order], owner[order], cut[order]
    pair = (inv_sorted[1:] == inv_sorted[:-1]) & ~cut_sorted[1:]
    a, b = own_sorted[:-1][pair], own_sorted[1:][pair]
    adj = sp.coo_matrix((np.ones(len(a)), (a, b)), shape=(m, m))
    n_parts, label = connected_components(adj, directed=False)
    if n_parts == 1:
        return np.zeros(m, dtype=bool)
    largest = np.argmax(np.bincount(label))
    return label != largest


def open_up(vertices: np.ndarray, triangles: np.ndarray, marks: dict[str, int],
            source: str) -> tuple[np.ndarray, list[Opening]]:
    """Triangles with the closed openings cut, and every opening's margins."""
    tris = np.asarray(triangles, dtype=np.int64)
    p = vertices[tris]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    total = float(area.sum())
    openings = []
    for name, names in OPENINGS.items():
        where = f"{name.replace('_', ' ')} contour of {source}"
        c0, c1, c2, c3 = (marks[n] for n in names)
        corners = (c0, c1, c2, c3)
        rim = boundary_vertices(tris, len(vertices))
        if rim[corners[1]] and rim[corners[3]]:
            openings.append(Opening(name, np.zeros(0, np.int64), np.zeros(0, np.int64), False))
            continue
        upper, lower = trace(vertices, tris, corners, where)
        loop = upper + lower[::-1][1:-1]
        edges = {(min(p, q), max(p, q)) for p, q in zip(loop, loop[1:] + loop[:1])}
        inside = _enclosed(tris, edges)
        p = vertices[tris]
        removed = float(area_of(vertices, tris[inside]))
        if not inside.any():
            raise UserError(f"cannot cut the {where}: the contour through {', '.join(names)} encloses no triangles")
        if removed > MAX_CUT * total:
            raise UserError(f"cannot cut the {where}: the contour through {', '.join(names)} would remove "
                            f"{100 * removed / total:.0f}% of the surface; check those landmarks")
        tris = tris[~inside]
        openings.append(Opening(name, np.array(upper), np.array(lower), True))
    del p, area
    return tris, openings


def area_of(vertices: np.ndarray, triangles: np.ndarray) -> float:
    p = vertices[np.asarray(triangles, dtype=np.int64)]
    return float(0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum())
