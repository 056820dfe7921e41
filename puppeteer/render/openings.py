"""Where the inside of the head can show: the screen rectangles of the mesh's openings.

The head is closed except for its openings (eye openings, the lip seam, perhaps a neck). Seen
from outside, a back face can only be visible through an opening: a ray that reaches the inner
side of the skin first must cross a surface spanning that opening's boundary loop, and the cone
from the loop's centroid to the loop is such a surface, whose projection lies in the convex hull
of the loop's projected vertices. So the screen box of each projected boundary loop bounds
where back faces can be seen, and the renderer rasterises back faces only there instead of
over the whole head (on llvmpipe that halves the cost of drawing the skin).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from puppeteer.face.geometry import boundary_edges
from puppeteer.render.camera import Camera

Rect = tuple[int, int, int, int]


def boundary_loops(triangles: np.ndarray, n_vertices: int | None = None) -> list[np.ndarray]:
    """Vertex indices of each connected loop of boundary edges (edges of a single triangle)."""
    tris = np.asarray(triangles, dtype=np.int64)
    if len(tris) == 0:
        return []
    n = int(tris.max()) + 1 if n_vertices is None else n_vertices
    boundary = boundary_edges(tris)
    if len(boundary) == 0:
        return []
    graph = coo_matrix((np.ones(len(boundary)), (boundary[:, 0], boundary[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    verts = np.unique(boundary)
    return [verts[labels[verts] == lab] for lab in np.unique(labels[verts])]


def opening_rects(camera: Camera, vertices: np.ndarray, loops: list[np.ndarray],
                  size: tuple[int, int], pad: int = 2) -> list[Rect]:
    """Pixel rectangles (x, y, w, h) that hold every opening's projection, clipped to the image.

    An opening with a vertex at or behind the camera plane gives the whole image.
    """
    width, height = size
    rects = []
    for loop in loops:
        p = camera.project(vertices[loop], size)
        if np.any(p[:, 2] <= 1e-6):
            return [(0, 0, width, height)]
        x0 = max(0, math.floor(p[:, 0].min()) - pad)
        y0 = max(0, math.floor(p[:, 1].min()) - pad)
        x1 = min(width, math.ceil(p[:, 0].max()) + pad)
        y1 = min(height, math.ceil(p[:, 1].max()) + pad)
        if x1 > x0 and y1 > y0:
            rects.append((x0, y0, x1 - x0, y1 - y0))
    return rects


def union(a: Rect, b: Rect) -> Rect:
    """The smallest rectangle holding both."""
    x0, y0 = min(a[0], b[0]), min(a[1], b[1])
    x1, y1 = max(a[0] + a[2], b[0] + b[2]), max(a[1] + a[3], b[1] + b[3])
    return (x0, y0, x1 - x0, y1 - y0)


def merge_rects(rects: list[Rect], slack: int = 40_000) -> list[Rect]:
    """Fewer, larger rectangles covering the same pixels, for fewer draw passes.

    Each back-face pass re-processes the whole mesh, which on llvmpipe costs more than
    rasterising a few tens of thousands of extra pixels, so two rectangles are merged when
    their union adds fewer than ``slack`` pixels to their areas (greedily, smallest cost first).
    """
    out = list(rects)
    area = lambda r: r[2] * r[3]  # noqa: E731
    while len(out) > 1:
        cost, i, j = min((area(union(a, b)) - area(a) - area(b), i, j)
                         for i, a in enumerate(out) for j, b in enumerate(out) if i < j)
        if cost >= slack:
            break
        merged = union(out[i], out[j])
        out = [r for k, r in enumerate(out) if k not in (i, j)] + [merged]
    return out


def intersect(a: Rect, b: Rect) -> Rect | None:
    """The overlap of two rectangles, None if they do not overlap."""
    x0, y0 = max(a[0], b[0]), max(a[1], b[1])
    x1, y1 = min(a[0] + a[2], b[0] + b[2]), min(a[1] + a[3], b[1] + b[3])
    return (x0, y0, x1 - x0, y1 - y0) if x1 > x0 and y1 > y0 else None
