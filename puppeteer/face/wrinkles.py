"""Bulges and wrinkles of the vector muscles (paper 4), applied after the parallel solve.

A contracting muscle piles the skin up across its axis. Per muscle, a wrinkle height ``a`` and a
count ``Nw`` (``wrinkle_height``, ``wrinkle_count`` in configs/face/muscles.toml; Nw = 1 gives
one broad bulge, as the zygomatic major's cheek). For the muscle v1 -> v2 with zone half-angle
theta and finish radius Rf (Figure 9 of the paper):

- the line pt-pr crosses the axis at v3, |v1 v3| = Rf cos(theta) from v1, perpendicular to it;
- the wrinkle zone is the part of the cone between pt-pr and the parallel line L = 3/4 |v1 v3|
  nearer to v1 (the trapezoid pl pk pr v3 pt);
- a vertex at distance l from pt-pr gets, with b = L / (2 Nw) and
  u = l - floor(l Nw / L) L / Nw (l folded into one period (0, 2b)),
  amp = a (1 - (u - b)^2 / b^2): Nw parabolic bumps, zero at their feet l = 0, 2b, ..., L.

As the paper says, l is measured on the vertex's rest position (before any muscle moved it), so
the whole profile is rig data, computed once here; a frame only scales it by each muscle's
contraction (so wrinkles grow smoothly from nothing), takes the maximum over the muscles whose
zones overlap, and moves the vertex that far along the normal of the already displaced skin.

Two choices of ours, where the paper is silent:

- the zone's sides are the cone's edges; a bump cut off there would leave a step in the skin, so
  over the outer ``EDGE_FADE`` of the half-angle the amplitude fades to zero (a smoothstep in
  theta - alpha); inside that the paper's full amplitude holds;
- a muscle only wrinkles the regions it may move (the cut-off flags of paper 5), so the frontalis
  never folds the upper eyelid; and the lips never wrinkle (``exclude``): they are a smooth
  surface of their own (paper 2.2), and the zygomatic's cheek bulge must not swell the lip corner.

Shading fix (Figure 11): where the bumps meet, at the inner feet l = 2b, 4b, ..., L - 2b, the
skin has a crease that the averaged vertex normal smooths away. Those vertices should be shaded
with the normals of their own triangles. A vertex rarely lies exactly on a foot line, so each
gets a *facet weight*: 1 on the line, falling linearly to 0 half an edge length away, times the
fade at the zone's sides, times how well the mesh resolves the wrinkle there (``resolved``: a
triangle as wide as a bump would only show as a facet), times the contraction (a resting face
has no crease), maximum over the muscles.
The renderer blends each triangle's own normal into a corner by that weight (skin.frag) and
``geometry.corner_normals`` does the same in numpy (tests, OBJ export).
"""

from __future__ import annotations

import threading

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

from puppeteer.face.muscles import MuscleSet
from puppeteer.face.waters import flagged_pairs, unit_axes

ZONE_FRACTION = 0.75     # L = 3/4 |v1 v3| (paper 4)
EDGE_FADE = 0.4          # fraction of the zone half-angle over which wrinkles fade out at its sides


def zone_coordinates(points: np.ndarray, v1: np.ndarray, axis: np.ndarray, theta: np.ndarray,
                     rf: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(l, zone_length, fade) of points in their muscles' wrinkle zones, rows paired with muscles.

    ``points`` (P, 3), ``v1`` (P, 3), unit ``axis`` (P, 3) v1 -> v2, ``theta`` (P,) radians,
    ``rf`` (P,). ``l`` is the distance from the line pt-pr, ``zone_length`` is L; ``fade`` is the
    fade at the zone's sides, and 0 outside the zone (outside the cone, or l outside [0, L]).
    """
    w = points - v1
    along = np.einsum("ij,ij->i", w, axis)
    dist = np.sqrt(np.einsum("ij,ij->i", w, w))
    far = rf * np.cos(theta)                                   # |v1 v3|
    length = ZONE_FRACTION * far
    l = far - along
    cos_a = np.clip(along / np.maximum(dist, 1e-300), -1.0, 1.0)
    alpha = np.arccos(cos_a)
    inside = (alpha <= theta) & (l >= 0.0) & (l <= length)
    t = np.clip((theta - alpha) / (EDGE_FADE * theta), 0.0, 1.0)
    fade = np.where(inside, t * t * (3.0 - 2.0 * t), 0.0)
    return l, length, fade


def parabola_train(l: np.ndarray, length: np.ndarray, count: np.ndarray) -> np.ndarray:
    """(P,) the paper's wrinkle function over a = 1: Nw parabolas between 0 and L (0 outside)."""
    b = length / (2.0 * count)
    u = l - np.floor(l * count / length) * length / count
    f = 1.0 - (u - b) ** 2 / (b * b)
    return np.where((l >= 0.0) & (l <= length), np.maximum(f, 0.0), 0.0)


def foot_weight(l: np.ndarray, length: np.ndarray, count: np.ndarray, tolerance: np.ndarray) -> np.ndarray:
    """(P,) 1 on an inner foot (l = 2b j, j = 1..Nw-1), 0 from ``tolerance`` away; 0 if Nw = 1."""
    period = length / count
    j = np.clip(np.rint(l / period), 1, np.maximum(count - 1, 1))
    weight = 1.0 - np.abs(l - j * period) / tolerance
    return np.where(count > 1, np.clip(weight, 0.0, 1.0), 0.0)


def mirror_map(vertices: np.ndarray, tolerance: float = 1e-9) -> np.ndarray | None:
    """(N,) index of each vertex's mirror image across x = 0, or None if the mesh is not symmetric."""
    distance, index = cKDTree(vertices).query(vertices * np.array([-1.0, 1.0, 1.0]))
    return index if len(vertices) and distance.max() <= tolerance else None


def _keys(sorted_triangles: np.ndarray, n: int) -> np.ndarray:
    """One int64 per triangle (corner indices sorted), to compare triangle sets."""
    t = sorted_triangles.astype(np.int64)
    return (t[:, 0] * n + t[:, 1]) * n + t[:, 2]


def resolved(period: np.ndarray, edge: np.ndarray) -> np.ndarray:
    """How fully the shading fix applies where a wrinkle ``period`` meets mesh edges of ``edge``.

    With four or more vertices per wrinkle the triangles at a foot lie on one flank each and
    their own normals draw the crease; with two or fewer they span most of a bump and their
    normals only show as facets. In between the fix fades in: clip((period / edge - 2) / 2, 0, 1).
    """
    return np.clip((period / edge - 2.0) / 2.0, 0.0, 1.0)


def edge_scale(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(N,) mean length of the edges at each vertex: how finely the mesh resolves a wrinkle there."""
    e = np.vstack([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    length = np.linalg.norm(vertices[e[:, 0]] - vertices[e[:, 1]], axis=1)
    total = np.bincount(e.ravel(), np.repeat(length, 2), minlength=len(vertices))
    count = np.bincount(e.ravel(), minlength=len(vertices))
    return total / np.maximum(count, 1)


class WrinkleField:
    """The wrinkle and bulge profiles of a MuscleSet on one mesh, and their per-frame application.

    Built once per rig: the (vertex, muscle) pairs with a non-zero profile, sorted by vertex,
    each with a * fade * train (its amplitude at full contraction) and its facet weight at full
    contraction; the S vertices concerned and the triangles around them (for their normals).
    A frame is a gather of contractions, two maximum-reductions per vertex, the normals of those
    S vertices and one scaled addition: no loop over muscles or vertices.
    """

    def __init__(self, muscles: MuscleSet, vertices: np.ndarray, triangles: np.ndarray,
                 region: np.ndarray, exclude: np.ndarray | None = None) -> None:
        self.n_vertices = len(vertices)
        self.n_muscles = len(muscles)
        has = muscles.wrinkle_count > 0
        pv, pm = flagged_pairs(muscles, region)
        keep = has[pm] if exclude is None else has[pm] & ~exclude[pv]
        pv, pm = pv[keep], pm[keep]
        l, length, fade = zone_coordinates(vertices[pv], muscles.v1[pm], unit_axes(muscles)[pm],
                                           muscles.omega[pm], muscles.rf[pm])
        count = muscles.wrinkle_count[pm].astype(np.float64)
        height = muscles.wrinkle_height[pm] * fade * parabola_train(l, length, count)
        edge = np.maximum(edge_scale(vertices, triangles)[pv], 1e-9)
        facet = fade * foot_weight(l, length, count, 0.5 * edge) * resolved(length / count, edge)
        keep = (height > 0.0) | (facet > 0.0)
        order = np.lexsort((pm[keep], pv[keep]))
        self.pv, self.pm = pv[keep][order], pm[keep][order]
        self.profile = np.stack([height[keep][order], facet[keep][order]])      # (2, P)
        self._height = np.ascontiguousarray(self.profile[0])
        self.vertices, self.starts = np.unique(self.pv, return_index=True)
        self.muscles = np.flatnonzero(has)
        self._setup_normals(vertices, triangles)

    def _setup_normals(self, vertices: np.ndarray, triangles: np.ndarray) -> None:
        """The triangles around the wrinkled vertices and an (S, T) incidence to sum their normals.

        On a mirror-symmetric mesh the normals are those of the triangulation and its mirror
        image together (triangle a b c mirrors to m(a) m(c) m(b), evaluated on the current
        positions): a triangulation of mirrored points cannot itself be symmetric (cyclic quads,
        such as those across the midline, take one diagonal or the other), and without this a
        symmetric pose would raise slightly asymmetric wrinkles. Triangles whose mirror image is
        in the mesh count twice; the others once, plus their mirror image once. Only those few
        extra triangles cost anything.
        """
        weight = np.ones(len(triangles))
        mirror = mirror_map(vertices)
        if mirror is not None:
            flipped = np.sort(mirror[triangles], axis=1)
            mesh_keys = _keys(np.sort(triangles, axis=1), len(vertices))
            mirrored = np.isin(_keys(flipped, len(vertices)), mesh_keys)
            weight[mirrored] = 2.0
            extra = mirror[triangles[~mirrored]][:, ::-1]
            triangles = np.vstack([triangles, extra])
            weight = np.r_[weight, np.ones(len(extra))]
        member = np.zeros(self.n_vertices, dtype=bool)
        member[self.vertices] = True
        around = np.flatnonzero(member[triangles].any(axis=1))
        self.triangles = np.ascontiguousarray(triangles[around])
        local = np.full(self.n_vertices, -1, dtype=np.intp)
        local[self.vertices] = np.arange(len(self.vertices))
        corner = local[self.triangles.reshape(-1)]
        cols = np.repeat(np.arange(len(around)), 3)
        ok = corner >= 0
        self.incidence = sp.csr_matrix((np.repeat(weight[around], 3)[ok], (corner[ok], cols[ok])),
                                       shape=(len(self.vertices), len(around)))
        # the corners of the triangles, to gather (coordinate, corner, triangle) planes with one
        # take from the transposed positions; flat indices of (coordinate, wrinkled vertex) into
        # positions.reshape(-1), for the one scatter
        self._corners = np.ascontiguousarray(self.triangles.T, dtype=np.intp)     # (corner, T)
        self._flat = (3 * self.vertices[None, :] + np.arange(3)[:, None]).astype(np.intp)
        # scratch for a frame (gathered corners, then edges; products; triangle normals), under a lock
        t = len(self.triangles)
        self._g = np.empty((3, 3, t))
        self._t = np.empty((2, t))
        self._n = np.empty((t, 3))
        self._length = np.empty(len(self.vertices))
        self._lock = threading.Lock()

    def _normals(self, positions: np.ndarray) -> np.ndarray:
        """(S, 3) area-weighted normal sums (not unit) of the wrinkled vertices on ``positions``.
        Call under ``_lock`` (the scratch arrays are shared)."""
        g = np.ascontiguousarray(positions.T).take(self._corners, axis=1, out=self._g, mode="wrap")
        g[:, 1:] -= g[:, :1]                                          # the edges, in place
        e1, e2 = g[:, 1], g[:, 2]
        a, b = self._t
        n = self._n
        for c, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):        # the cross product e1 x e2
            np.multiply(e1[i], e2[j], out=a)
            np.multiply(e1[j], e2[i], out=b)
            np.subtract(a, b, out=n[:, c])
        return self.incidence @ n

    @property
    def size(self) -> int:
        """How many (vertex, muscle) pairs can wrinkle."""
        return len(self.pv)

    def active(self, contractions: np.ndarray) -> bool:
        """Whether any muscle with wrinkles is contracted."""
        return bool(self.size) and bool(np.any(contractions[self.muscles] > 0.0))

    def amplitudes(self, contractions: np.ndarray) -> np.ndarray:
        """(2, S): (S,) heights in cm and (S,) facet weights of ``self.vertices`` for (K,) contractions."""
        scale = np.clip(contractions, 0.0, 1.0)[self.pm]
        return np.maximum.reduceat(self.profile * scale, self.starts, axis=1)

    def apply(self, positions: np.ndarray, contractions: np.ndarray) -> None:
        """Raise the wrinkles on displaced ``positions`` (N, 3) C-contiguous float64, in place,
        for (K,) contractions."""
        if not positions.flags.c_contiguous:
            raise ValueError("positions must be C-contiguous (they are changed in place)")
        # np.clip's bounds, as two ufuncs (cheaper on a few dozen values); no pair contracted
        # means nothing to raise (``active``: the heights would all be zero)
        scale = np.minimum(np.maximum(contractions, 0.0), 1.0).take(self.pm, mode="wrap")
        if not (scale > 0.0).any():
            return
        scale *= self._height
        height = np.maximum.reduceat(scale, self.starts)
        with self._lock:
            n = self._normals(positions)                                  # (S, 3)
            length = np.einsum("ij,ij->i", n, n, out=self._length)
            np.sqrt(length, out=length)
            np.maximum(length, 1e-300, out=length)
            np.divide(height, length, out=length)
            n *= length[:, None]                                          # unit normal times height
            flat = positions.reshape(-1)
            flat[self._flat] += n.T

    def facets(self, contractions: np.ndarray) -> np.ndarray:
        """(N,) float32 facet weights in 0..1 for (K,) contractions (zero where there is no crease)."""
        out = np.zeros(self.n_vertices, dtype=np.float32)
        if self.active(contractions):
            out[self.vertices] = self.amplitudes(contractions)[1]
        return out
