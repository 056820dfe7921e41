"""Waters' vector muscles (paper 3.1) as a solver stage, with the speed-ups of paper 5.

Formulas (continuous form, NOTES.md), for a vertex p and a muscle v1 -> v2 with zone angle Omega,
fall-off radii Rs < Rf, elasticity k, contraction increment c:

    D = |v1 - p|,  alpha = angle(v1 -> v2, v1 -> p),  in the zone iff D <= Rf and alpha <= Omega
    R = cos((1 - D/Rs) pi/2)             for D <= Rs     (0 at v1, 1 at Rs)
      = cos((D - Rs)/(Rf - Rs) pi/2)     for Rs < D <= Rf (1 at Rs, 0 at Rf)
    A = cos(alpha) cos(alpha/Omega pi/2)                  (Waters' cos(alpha), faded to 0 at Omega)
    p' = p + c k A R (v1 - p)/D

The angular fade is our choice: the paper's A = cos(alpha) alone jumps from cos(Omega) to zero at
the cone's edge and creases the skin there. Multiplying by cos(alpha/Omega pi/2) keeps Waters'
shape near the axis and reaches zero, with a finite slope, exactly at the edge.

Speed (paper 5): the cut-off (a muscle only meets vertices of its flagged regions, which are
contiguous index ranges) and a safe distance cut are applied once, when the stage is built
(``candidate_pairs``). The surviving (muscle, vertex) pairs are laid out vertex-major in a dense
(L, U) grid, slot j of vertex i holding its j-th muscle and empty slots padded with a zone that
contains nothing (``DenseBlock``). A step then gathers one contiguous slice of positions, runs a
fixed sequence of about forty array operations over the grid (zone test with squared lengths and
no division, then the fall-off factors), sums over the slots and adds one contiguous slice back:
no Python loop per muscle or vertex and no scattered writes. The fall-off factors are computed in
float32 (float32 trigonometry is SIMD in numpy and about fifteen times faster than float64; the
positions themselves stay float64), which agrees with the float64 reference to well under 1e-5 cm.
"""

from __future__ import annotations

import threading

import numpy as np

from puppeteer.face.muscles import MuscleSet
from puppeteer.face.solver import Stage

F32 = np.float32
_CONSTANTS = ("rf2", "cos2", "rs", "nfin", "fout", "ang")
_TINY = F32(1e-30)
_ONE = F32(1.0)


def zone_distance(points: np.ndarray, v1: np.ndarray, axis: np.ndarray, omega: np.ndarray,
                  rf: np.ndarray) -> np.ndarray:
    """(P,) distance from each point to its muscle's zone (cone of half-angle omega <= pi/2, radius rf).

    Rows pair up: point i against the zone (v1[i], unit axis[i], omega[i], rf[i]). Zero inside.
    The zone is convex and symmetric about its axis, so the nearest point lies in the plane of the
    axis and the point: on the sphere cap, on the cone's edge line, or at the rim.
    """
    w = points - v1
    dist = np.sqrt(np.einsum("ij,ij->i", w, w))
    cos_b = np.einsum("ij,ij->i", w, axis) / np.maximum(dist, 1e-300)
    gap = np.arccos(np.clip(cos_b, -1.0, 1.0)) - omega
    foot = dist * np.cos(gap)
    side = dist * np.sin(gap)
    rim = np.sqrt(np.maximum(dist * dist + rf * rf - 2.0 * dist * rf * np.cos(gap), 0.0))
    outside = np.where(gap >= np.pi / 2, dist, np.where(foot <= rf, side, rim))
    return np.where(gap <= 0.0, np.maximum(dist - rf, 0.0), outside)


def region_ranges(region: np.ndarray, n_regions: int) -> np.ndarray:
    """(n_regions, 2) [first, stop) vertex range of regions 1..n_regions (region-ordered mesh)."""
    region = np.asarray(region)
    if len(region) and np.any(np.diff(region.astype(np.int64)) < 0):
        raise ValueError("mesh vertices are not ordered by region; the cut-off needs contiguous regions")
    numbers = np.arange(1, n_regions + 1)
    return np.stack([np.searchsorted(region, numbers, "left"),
                     np.searchsorted(region, numbers, "right")], axis=1)


def unit_axes(muscles: MuscleSet) -> np.ndarray:
    """(K, 3) unit vectors v1 -> v2."""
    axis = muscles.v2 - muscles.v1
    return axis / np.linalg.norm(axis, axis=1, keepdims=True)


def flagged_pairs(muscles: MuscleSet, region: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(vertex, muscle) index arrays of every vertex in every muscle's flagged regions (the cut-off)."""
    ranges = region_ranges(region, muscles.regions.shape[1])
    pv_parts, pm_parts = [np.zeros(0, dtype=np.intp)], [np.zeros(0, dtype=np.intp)]
    for m in range(len(muscles)):
        for r in np.flatnonzero(muscles.regions[m]):
            first, stop = ranges[r]
            pv_parts.append(np.arange(first, stop, dtype=np.intp))
            pm_parts.append(np.full(stop - first, m, dtype=np.intp))
    return np.concatenate(pv_parts), np.concatenate(pm_parts)


def candidate_pairs(muscles: MuscleSet, vertices: np.ndarray, region: np.ndarray,
                    extra_motion: np.ndarray | None = None,
                    distance_cut: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The (vertex, muscle) pairs that can ever be in a zone, sorted by vertex then muscle, and B.

    After the region cut-off, a distance cut at rest that stays safe while vertices move: a vertex
    is only displaced by muscles whose zone it is in, and each muscle moves it by at most k over a
    whole solve (A <= 1, R <= 1, increments add up to the level <= 1). So with
    B = extra + (sum of k over the muscles whose zone lies within B of the vertex at rest), the
    vertex never leaves the ball of radius B around its rest position (by induction over the
    steps), and a pair is needed only if its zone comes within B. B is found by iterating down from
    the sum over all flagged muscles; it only decreases, so this ends after a few rounds.
    ``extra_motion`` (N,) is how far other stages can move each vertex. ``distance_cut=False``
    keeps every flagged pair (to check that the cut changes nothing). Returns pv, pm, B (N,).
    """
    n = len(vertices)
    extra = np.zeros(n) if extra_motion is None else np.asarray(extra_motion, dtype=np.float64)
    pv, pm = flagged_pairs(muscles, region)
    gap = zone_distance(vertices[pv], muscles.v1[pm], unit_axes(muscles)[pm], muscles.omega[pm],
                        muscles.rf[pm])
    bound = extra + np.bincount(pv, muscles.k[pm], minlength=n)
    while True:
        near = gap <= bound[pv] * (1.0 + 1e-9) + 1e-9
        new = extra + np.bincount(pv, muscles.k[pm] * near, minlength=n)
        if np.array_equal(new, bound):
            break
        bound = new
    if not distance_cut:
        near = np.ones(len(pv), dtype=bool)
    order = np.lexsort((pm[near], pv[near]))
    return pv[near][order], pm[near][order], bound


def muscle_table(muscles: MuscleSet) -> dict[str, np.ndarray]:
    """Per-muscle constants in the form a step uses, float32, with an extra padding row K.

    rf2 = Rf^2, cos2 = cos^2(Omega), nfin = -(pi/2)/Rs, fout = (pi/2)/(Rf - Rs), ang = (pi/2)/Omega,
    axis = the unit vector v2 -> v1 (negated, so that (p -> v1).axis is (v1 -> p).(v1 -> v2)/|v1 v2|).
    The padding row has Rf^2 = -1 and k = 0, so an empty slot is never in its zone and adds nothing.
    """
    def pad(values: np.ndarray, fill: float) -> np.ndarray:
        return np.concatenate([values, [fill]]).astype(F32)
    rs, rf, om = muscles.rs, muscles.rf, muscles.omega
    table = {
        "rf2": pad(rf * rf, -1.0), "cos2": pad(np.cos(om) ** 2, 1.0), "rs": pad(rs, 1.0),
        "nfin": pad(-(np.pi / 2) / rs, -1.0), "fout": pad((np.pi / 2) / (rf - rs), 1.0),
        "ang": pad((np.pi / 2) / om, 1.0), "k": pad(muscles.k, 0.0),
    }
    table["v1"] = np.concatenate([muscles.v1, np.zeros((1, 3))]).astype(F32)
    table["axis"] = np.concatenate([-unit_axes(muscles), np.zeros((1, 3))]).astype(F32)
    return table


# Cost model for splitting a grid into segments, in grid cells: one more segment costs about as
# much as this many cells (some forty numpy calls of ~1.5 us against ~8 ns per cell, measured).
SEGMENT_OVERHEAD_CELLS = 7000


def plan_segments(counts: np.ndarray, cuts: np.ndarray) -> list[tuple[int, int]]:
    """Split [0, len(counts)) at some of ``cuts`` to minimise padded cells plus per-segment cost.

    ``counts`` (U,) pairs per vertex; a segment's grid has max(counts) rows over its vertices, so a
    region with few muscles next to one with many wastes cells unless it gets its own segment.
    Cuts are region starts (at most a dozen), so an exhaustive dynamic programme is instant.
    """
    points = sorted({0, len(counts), *[int(c) for c in cuts if 0 < c < len(counts)]})
    best = {0: (0.0, [])}
    for j in range(1, len(points)):
        options = []
        for i in range(j):
            a, b = points[i], points[j]
            cells = int(counts[a:b].max()) * (b - a)
            if cells == 0:
                options.append((best[i][0], best[i][1]))
                continue
            options.append((best[i][0] + cells + SEGMENT_OVERHEAD_CELLS, best[i][1] + [(a, b)]))
        best[j] = min(options, key=lambda o: o[0])
    return best[len(points) - 1][1]


class Segment:
    """Pairs laid out vertex-major over one contiguous vertex range [first, stop).

    ``slots`` (L, U) holds the muscle of slot j of vertex first + i (K = empty); every per-pair
    constant is gathered into the same layout once, so a step reads only contiguous arrays.
    """

    def __init__(self, table: dict[str, np.ndarray], pv: np.ndarray, pm: np.ndarray,
                 first: int, stop: int) -> None:
        n_muscles = len(table["rs"]) - 1
        self.first, self.stop = first, stop
        local = pv - first
        counts = np.bincount(local, minlength=stop - first)
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
        slot = np.arange(len(pv)) - starts[local]
        self.slots = np.full((int(counts.max()), stop - first), n_muscles, dtype=np.intp)
        self.slots[slot, local] = pm
        for name in _CONSTANTS:
            setattr(self, name, table[name][self.slots])
        self.k = table["k"][self.slots]
        self.v1 = np.ascontiguousarray(np.moveaxis(table["v1"][self.slots], 2, 0))
        self.axis = np.ascontiguousarray(np.moveaxis(table["axis"][self.slots], 2, 0))
        shape = self.slots.shape
        self._p = np.empty((3, shape[1]), F32)
        self._d = np.empty((3, *shape), F32)
        self._f = [np.empty(shape, F32) for _ in range(7)]
        self._m = [np.empty(shape, bool) for _ in range(2)]
        self._s = np.empty((3, shape[1]), F32)

    @property
    def cells(self) -> int:
        return self.slots.size

    def step(self, positions: np.ndarray, amounts: np.ndarray | float, delta: np.ndarray) -> None:
        """Add into ``delta`` the displacement for increments ``amounts`` ((K + 1,) or one for all)."""
        d, (d2, dot, t1, t2, t3, inv, w), (mask, m2) = self._d, self._f, self._m
        np.copyto(self._p, positions[self.first:self.stop].T, casting="same_kind")
        for c in range(3):
            np.subtract(self.v1[c], self._p[c], out=d[c])                # p -> v1
        np.multiply(d[0], d[0], out=d2)
        np.multiply(d[0], self.axis[0], out=dot)                          # (v1 -> p).axis, with the
        for c in (1, 2):                                                  # axis stored negated
            np.multiply(d[c], d[c], out=t1)
            d2 += t1
            np.multiply(d[c], self.axis[c], out=t1)
            dot += t1
        # In the zone: D^2 <= Rf^2 and alpha <= Omega as dot >= 0 and dot^2 >= cos^2(Omega) D^2.
        np.less_equal(d2, self.rf2, out=mask)
        np.greater_equal(dot, 0.0, out=m2)
        mask &= m2
        np.multiply(dot, dot, out=t1)
        np.multiply(self.cos2, d2, out=t2)
        np.greater_equal(t1, t2, out=m2)
        mask &= m2
        dist = np.sqrt(d2, out=d2)
        np.add(dist, _TINY, out=inv)
        np.divide(_ONE, inv, out=inv)
        cos_a = np.multiply(dot, inv, out=dot)
        np.clip(cos_a, -_ONE, _ONE, out=cos_a)
        angular = np.arccos(cos_a, out=t1)                                # alpha
        angular *= self.ang
        np.cos(angular, out=angular)
        angular *= cos_a                                                  # A
        x = np.subtract(dist, self.rs, out=t2)                            # R = cos(|t|) with t the
        np.multiply(x, self.fout, out=t3)                                 # fall-off argument of
        np.multiply(x, self.nfin, out=x)                                  # whichever side D is on
        radial = np.maximum(x, t3, out=x)
        np.cos(radial, out=radial)
        if isinstance(amounts, np.ndarray):
            amounts.take(self.slots, out=w)
            w *= self.k
        else:
            np.multiply(self.k, F32(amounts), out=w)
        w *= angular
        w *= radial
        w *= inv
        w *= mask
        for c in range(3):
            d[c] *= w
        np.sum(d, axis=1, out=self._s)
        delta[self.first:self.stop] += self._s.T


class DenseBlock:
    """A set of pairs as grid segments (split at region starts where that saves work).

    Scratch buffers are allocated once per segment; a lock makes concurrent solves of one rig safe.
    """

    def __init__(self, table: dict[str, np.ndarray], pv: np.ndarray, pm: np.ndarray,
                 cuts: np.ndarray) -> None:
        self.size = len(pv)
        self.segments: list[Segment] = []
        if len(pv):
            first, stop = int(pv.min()), int(pv.max()) + 1
            counts = np.bincount(pv - first, minlength=stop - first)
            for a, b in plan_segments(counts, np.asarray(cuts) - first):
                keep = (pv >= first + a) & (pv < first + b)
                self.segments.append(Segment(table, pv[keep], pm[keep], first + a, first + b))
        self._lock = threading.Lock()

    @property
    def cells(self) -> int:
        """Grid cells evaluated per step (pairs plus padding)."""
        return sum(s.cells for s in self.segments)

    def add_displacement(self, positions: np.ndarray, amounts: np.ndarray | float, delta: np.ndarray) -> None:
        """Add into ``delta`` (N, 3) the displacement for the increments ``amounts``.

        ``amounts`` is (K + 1,) float32 per muscle (last entry 0, the padding), or one number when
        every muscle of the block advances by the same increment (the common case; no gather).
        """
        with self._lock:
            for segment in self.segments:
                segment.step(positions, amounts, delta)


class MuscleStage(Stage):
    """The Waters vector muscles of a MuscleSet as one solver stage."""

    def __init__(self, muscles: MuscleSet, vertices: np.ndarray, region: np.ndarray,
                 extra_motion: np.ndarray | None = None, distance_cut: bool = True) -> None:
        self.muscles = muscles
        self.names = muscles.names
        self.low = np.zeros(len(muscles))
        self.high = np.ones(len(muscles))
        self.pv, self.pm, bound = candidate_pairs(muscles, vertices, region, extra_motion,
                                                    distance_cut)
        self._own_bound = bound - (0.0 if extra_motion is None else extra_motion)
        self._table = muscle_table(muscles)
        self._cuts = region_ranges(region, muscles.regions.shape[1])[:, 0]
        self.full = DenseBlock(self._table, self.pv, self.pm, self._cuts)
        self._blocks: dict[bytes, DenseBlock] = {}

    @property
    def n_pairs(self) -> int:
        return len(self.pv)

    def motion_bound(self) -> np.ndarray:
        return self._own_bound

    def block(self, active: np.ndarray) -> DenseBlock:
        """The pairs of the ``active`` (K,) muscles; cached by the set (derived data, not results)."""
        if active.all():
            return self.full
        key = active.tobytes()
        found = self._blocks.get(key)
        if found is None:
            keep = active[self.pm]
            found = DenseBlock(self._table, self.pv[keep], self.pm[keep], self._cuts)
            if sum(b.cells for b in self._blocks.values()) + found.cells > 4 * max(self.full.cells, 1):
                self._blocks.clear()
            self._blocks[key] = found
        return found

    def add_displacement(self, positions: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                         only: int | None = None) -> None:
        active = amounts != 0.0
        if only is not None:
            active = np.zeros(len(amounts), dtype=bool)
            active[only] = amounts[only] != 0.0
        if not active.any():
            return
        moving = amounts[active]
        if np.all(moving == moving[0]):
            step: np.ndarray | float = float(moving[0])
        else:
            step = np.zeros(len(amounts) + 1, F32)
            step[:-1] = amounts
        self.block(active).add_displacement(positions, step, delta)
