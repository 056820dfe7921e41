"""Ground-truth 2D positions of the rig's named landmarks on a rendered image, with visibility.

A landmark that lies on the skin (within ``SURFACE`` cm of it at rest: eye corners, lid tops,
mouth corners, nose tip, chin...) is tied to the nearest point of the skin, a triangle and
barycentric weights, and follows that triangle as the face moves: its ground truth is on the
drawn surface, and a midline point (the nose tip) stays on the midline. Landmarks
inside the head (the eyeball centres, the jaw pivots) keep their rest position and are never
visible.

Faces rigged from the MediaPipe canonical face mesh also get its 468 points (``mediapipe``),
each exactly at its rigged vertex, visible by the same test.

Image coordinates are pixels with the origin at the top-left corner of the image and y down,
as image files and most detectors use them; pixel (col, row) covers [col, col+1) x [row, row+1).
A point is visible when it is inside the image, in front of the camera and no skin triangle
crosses the line of sight between the camera and the point more than ``SIGHT`` in front of it:
a Moller-Trumbore ray cast, exact for the skin, over the triangles whose projected box holds the
point (a few dozen of thousands). The eyeballs are not occluders: no surface landmark sits
behind an eyeball.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SURFACE = 0.6               # cm: a landmark this close to the skin at rest is on it (the closed
                            # lips' inner points are 0.45 from their lip; eyeball centres 1.4)
LIP_PARTS = ("upper_lip", "lower_lip")
SIGHT = 0.25                # cm: skin this close in front of the point is the point's own feature
                            # (a point on a silhouette, seen at a grazing angle)


@dataclass(frozen=True)
class Anchors:
    """Where each landmark sits on the skin: a triangle (-1 inside the head) and barycentric
    weights of its corners, and the rest position (what interior landmarks keep)."""

    names: tuple[str, ...]
    triangle: np.ndarray        # (L,) int, -1 for interior landmarks
    weights: np.ndarray         # (L, 3) barycentric weights in that triangle
    rest: np.ndarray            # (L, 3)


def closest_on_triangles(point: np.ndarray, corners: np.ndarray) -> tuple[int, np.ndarray, float]:
    """(triangle, barycentric weights, distance) of the point of the triangles (T, 3, 3) nearest
    ``point``: its projection on a triangle's plane where that falls inside, else a corner."""
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    n = np.cross(b - a, c - a)
    area2 = np.einsum("tk,tk->t", n, n)
    ok = area2 > 1e-18
    n_unit = n / np.sqrt(np.where(ok, area2, 1.0))[:, None]
    height = np.einsum("tk,tk->t", point - a, n_unit)
    q = point - height[:, None] * n_unit                  # the projection on each plane
    wa = np.einsum("tk,tk->t", np.cross(c - b, q - b), n) / np.where(ok, area2, 1.0)
    wb = np.einsum("tk,tk->t", np.cross(a - c, q - c), n) / np.where(ok, area2, 1.0)
    wc = 1.0 - wa - wb
    inside = ok & (wa >= 0) & (wb >= 0) & (wc >= 0)
    plane = np.where(inside, np.abs(height), np.inf)
    corner = np.linalg.norm(corners - point, axis=2)      # (T, 3)
    best_plane = int(plane.argmin())
    best_corner = np.unravel_index(int(corner.argmin()), corner.shape)
    if plane[best_plane] <= corner[best_corner]:
        return best_plane, np.array([wa[best_plane], wb[best_plane], wc[best_plane]]), float(plane[best_plane])
    weights = np.zeros(3)
    weights[best_corner[1]] = 1.0
    return int(best_corner[0]), weights, float(corner[best_corner])


def _own_part(mesh, name: str) -> np.ndarray:
    """The triangles a landmark may sit on: a lip's own (the closed lips' inner landmarks lie
    between both lips, and must follow theirs as the mouth opens), else all of them."""
    part = next((p for p in LIP_PARTS if name.startswith(p)), None)
    mask = mesh.subregions.get(part) if part else None
    if mask is None or not mask.any():
        return np.arange(len(mesh.triangles))
    return np.flatnonzero(np.asarray(mask)[np.asarray(mesh.triangles)].any(axis=1))


def anchors(mesh) -> Anchors:
    names = tuple(mesh.landmarks)
    rest = np.array([mesh.landmarks[n] for n in names], dtype=np.float64).reshape(-1, 3)
    corners = np.asarray(mesh.vertices, np.float64)[np.asarray(mesh.triangles)]
    triangle = np.full(len(names), -1, dtype=np.intp)
    weights = np.zeros((len(names), 3))
    for i, (name, point) in enumerate(zip(names, rest)):
        allowed = _own_part(mesh, name)
        t, w, distance = closest_on_triangles(point, corners[allowed])
        if distance <= SURFACE:
            triangle[i], weights[i] = allowed[t], w
    return Anchors(names, triangle, weights, rest)


def at_vertices(names: tuple[str, ...], vertices: np.ndarray, mesh) -> Anchors:
    """Anchors exactly at the given vertices (-1: a point the mesh lost), named ``names``."""
    triangles = np.asarray(mesh.triangles)
    first = np.full(mesh.n_vertices, -1, dtype=np.intp)
    corner = np.zeros(mesh.n_vertices, dtype=np.intp)
    for c in (2, 1, 0):                               # the first triangle using each vertex
        first[triangles[::-1, c]] = np.arange(len(triangles))[::-1]
        corner[triangles[::-1, c]] = c
    vertices = np.asarray(vertices, dtype=np.intp)
    have = vertices >= 0
    triangle = np.where(have, first[np.where(have, vertices, 0)], -1)
    weights = np.zeros((len(names), 3))
    weights[np.flatnonzero(triangle >= 0), corner[vertices[triangle >= 0]]] = 1.0
    rest = np.full((len(names), 3), np.nan)                # a lost point is nowhere (NaN)
    rest[have] = mesh.vertices[vertices[have]]
    return Anchors(tuple(names), triangle, weights, rest)


MEDIAPIPE_POINTS = 468


def mediapipe(face_dir: str, mesh) -> Anchors | None:
    """The 468 MediaPipe face-mesh points of a face rigged from that mesh (its rig.json maps
    each rigged vertex to the source's, numbered up to 467), named ``mp.<k>``; the few the
    rigging cut away (inside the eye and mouth openings) at NaN, never visible. None for any
    other face."""
    import json
    from pathlib import Path
    try:
        original = json.loads((Path(face_dir) / "rig.json").read_text()).get("original_index")
    except (OSError, ValueError, AttributeError):
        return None
    if not isinstance(original, list) or len(original) != mesh.n_vertices:
        return None
    original = np.asarray(original, dtype=np.intp)
    if not len(original) or original.min() < 0 or original.max() != MEDIAPIPE_POINTS - 1:
        return None
    vertex = np.full(MEDIAPIPE_POINTS, -1, dtype=np.intp)
    vertex[original[::-1]] = np.arange(len(original))[::-1]    # the first rigged copy of each point
    return at_vertices(tuple(f"mp.{k}" for k in range(MEDIAPIPE_POINTS)), vertex, mesh)


def positions(a: Anchors, vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(L, 3) world positions of the landmarks on posed ``vertices``."""
    out = a.rest.copy()
    on = a.triangle >= 0
    corners = np.asarray(vertices, np.float64)[np.asarray(triangles)[a.triangle[on]]]   # (l, 3, 3)
    out[on] = np.einsum("lc,lck->lk", a.weights[on], corners)
    return out


def occluded(origin: np.ndarray, points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(L,) True where a triangle of ``triangles`` (T, 3, 3) hides the point (``occluded_by``)."""
    return np.asarray(occluded_by(origin, points, triangles).any(axis=1))


def occluded_by(origin: np.ndarray, points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(L, T) True where triangle t crosses the line of sight from ``origin`` to point l further
    than ``SIGHT`` cm in front of the point (Moller-Trumbore)."""
    d = points - origin                                   # (L, 3), segment t in (0, 1)
    near = 1.0 - SIGHT / np.linalg.norm(d, axis=1)[:, None]
    v0, e1, e2 = triangles[:, 0], triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]
    p = np.cross(d[:, None, :], e2[None])                 # (L, T, 3)
    det = np.einsum("tk,ltk->lt", e1, p)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origin - v0                                       # (T, 3)
    u = np.einsum("tk,ltk->lt", s, p) * inv
    q = np.cross(s, e1)                                   # (T, 3)
    v = np.einsum("lk,tk->lt", d, q) * inv
    t = np.einsum("tk,tk->t", e2, q)[None] * inv
    return ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-9) & (t < near)


def candidates(screen: np.ndarray, triangles: np.ndarray, xy: np.ndarray) -> list[np.ndarray]:
    """For each of the (L, 2) screen points, the triangles whose projected bounding box holds it
    (only those can cross its line of sight; ``screen`` is (N, 3) projected vertices, x, y, w).
    Triangles with a corner behind the camera are always candidates."""
    x, y, w = (screen[:, k][triangles] for k in range(3))   # (T, 3) each
    lox, hix, loy, hiy = x.min(axis=1), x.max(axis=1), y.min(axis=1), y.max(axis=1)
    behind = (w <= 0).any(axis=1)
    return [np.flatnonzero(((lox <= px) & (px <= hix) & (loy <= py) & (py <= hiy)) | behind) for px, py in xy]


def locate(a: Anchors, vertices: np.ndarray, triangles: np.ndarray, camera, size: tuple[int, int]
           ) -> dict[str, tuple[float, float, bool]]:
    """{name: (x, y, visible)} in image pixels (top-left origin, y down) for ``camera`` at ``size``."""
    points = positions(a, vertices, triangles)
    projected = camera.project(points, size)
    x, y = projected[:, 0], size[1] - projected[:, 1]
    inside = (projected[:, 2] > 0) & (x >= 0) & (x < size[0]) & (y >= 0) & (y < size[1])
    visible = inside & (a.triangle >= 0)
    if visible.any():
        vertices, triangles = np.asarray(vertices, np.float64), np.asarray(triangles)
        screen = camera.project(vertices, size)
        index = np.flatnonzero(visible)
        near = candidates(screen, triangles, projected[index, :2])
        tested = np.unique(np.concatenate(near))             # all landmarks' candidates at once
        if len(tested):
            hits = occluded_by(camera.position, points[index], vertices[triangles[tested]])
            for row, (i, mine) in enumerate(zip(index, near)):
                visible[i] = not hits[row, np.searchsorted(tested, mine)].any()
    return {n: (float(x[i]), float(y[i]), bool(visible[i])) for i, n in enumerate(a.names)}
