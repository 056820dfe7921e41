"""Waters' vector muscles (paper 3.1) as a solver stage, with the speed-ups of paper 5.

Formulas (continuous form, docs/paper-map.md correction 1), for a vertex p and a muscle v1 -> v2 with zone angle Omega,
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
(``candidate_pairs``). The surviving (muscle, vertex) pairs are stored as flat per-pair arrays of
the constants a step needs, layered so that forming p -> v1 is a few slice subtractions
(``PairBlock``). A step runs the zone test (squared lengths, no division) over all candidate
pairs at once; only about a quarter of them are inside a zone at any time (the distance cut is
safe, so it is generous), so the fall-off factors, with their roots and trigonometry, run over
those pairs alone, gathered by one index array, and are summed per vertex by ``bincount``. No
Python loop per muscle or per vertex. When only some muscles move in a step, the others' pairs
are masked out at the zone test of the one block of all pairs (a block per set of moving muscles,
cached, was rebuilt a few times a frame under a live performance, whose set changes all the
time, and the building cost more than the solve). The fall-off factors are computed in float32
(float32 trigonometry is SIMD in numpy and about fifteen times faster than float64), and so is
p -> v1, from positions rounded to float32 after the gather (under 1e-6 cm at a head's
coordinates); the result agrees with the float64 reference to well under 1e-5 cm.
Every ``take`` into a scratch buffer passes ``mode="wrap"``: in numpy's default mode ("raise")
a ``take(..., out=)`` first copies ``out`` so that a bad index cannot leave it half written; the
indices here are valid by construction, so "wrap" gives the same values without that copy.

The solve's first step starts from the rest positions, whatever the levels, so its zone tests
and fall-offs are rig data: the displacement per unit of each muscle's contraction at rest is
kept as one sparse matrix (``rest_field``), and that step is one sparse product in float64
(``MuscleStage.add_rest_step``). With the paper's dc = 0.2 a face at levels up to 0.2 is solved
by that product alone, and a face at 0.5 takes one product and two full steps instead of three.
"""

from __future__ import annotations

import threading

import numpy as np
import scipy.sparse as sp

from puppeteer.face.muscles import MuscleSet
from puppeteer.face.solver import Stage

F32 = np.float32
_CONSTANTS = ("rf2", "cos2", "rs", "nfin", "fout", "ang")
_ROWS = 13           # PairBlock._table: axis (3), p -> v1 (3), projection, D^2, rs, nfin, fout, ang, k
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


def flagged_pairs(muscles: MuscleSet, region: np.ndarray, aux_regions: np.ndarray | None = None,
                  skip: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(point, muscle) index arrays of every point in every muscle's flagged regions (the cut-off).

    Points are the N region-ordered vertices of ``region`` (one range per region), then the
    auxiliary points, whose (A, R) ``aux_regions`` flags say which regions' muscles may move
    them. ``skip`` (P,) bool drops points no muscle needs to move (carried by another stage).
    """
    ranges = region_ranges(region, muscles.regions.shape[1])
    pv_parts, pm_parts = [np.zeros(0, dtype=np.intp)], [np.zeros(0, dtype=np.intp)]
    for m in range(len(muscles)):
        for r in np.flatnonzero(muscles.regions[m]):
            first, stop = ranges[r]
            pv_parts.append(np.arange(first, stop, dtype=np.intp))
            pm_parts.append(np.full(stop - first, m, dtype=np.intp))
        if aux_regions is not None and len(aux_regions):
            aux = len(region) + np.flatnonzero((aux_regions & muscles.regions[m]).any(axis=1))
            pv_parts.append(aux.astype(np.intp))
            pm_parts.append(np.full(len(aux), m, dtype=np.intp))
    pv, pm = np.concatenate(pv_parts), np.concatenate(pm_parts)
    if skip is not None:
        keep = ~skip[pv]
        pv, pm = pv[keep], pm[keep]
    return pv, pm


def candidate_pairs(muscles: MuscleSet, vertices: np.ndarray, region: np.ndarray,
                    extra_motion: np.ndarray | None = None, distance_cut: bool = True,
                    aux_regions: np.ndarray | None = None,
                    skip: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The (vertex, muscle) pairs that can ever be in a zone, sorted by vertex then muscle, and B.

    After the region cut-off, a distance cut at rest that stays safe while vertices move: a vertex
    is only displaced by muscles whose zone it is in, and each muscle moves it by at most k over a
    whole solve (A <= 1, R <= 1, increments add up to the level <= 1). So with
    B = extra + (sum of k over the muscles whose zone lies within B of the vertex at rest), the
    vertex never leaves the ball of radius B around its rest position (by induction over the
    steps), and a pair is needed only if its zone comes within B. B is found by iterating down from
    the sum over all flagged muscles; it only decreases, so this ends after a few rounds.
    ``extra_motion`` (P,) is how far other stages can move each point (inf: unknown, every
    flagged pair is kept). ``distance_cut=False`` keeps every flagged pair (to check that the cut
    changes nothing). ``vertices`` may hold auxiliary points after the N of ``region``, see
    ``flagged_pairs`` for them and ``skip``. Returns pv, pm and the muscles' own part of B (P,).
    """
    n = len(vertices)
    extra = np.zeros(n) if extra_motion is None else np.asarray(extra_motion, dtype=np.float64)
    pv, pm = flagged_pairs(muscles, region, aux_regions, skip)
    gap = zone_distance(vertices[pv], muscles.v1[pm], unit_axes(muscles)[pm], muscles.omega[pm],
                        muscles.rf[pm])
    own = np.bincount(pv, muscles.k[pm], minlength=n)
    while True:
        near = gap <= (extra + own)[pv] * (1.0 + 1e-6) + 1e-6     # slack for the float32 step
        new = np.bincount(pv, muscles.k[pm] * near, minlength=n)
        if np.array_equal(new, own):
            break
        own = new
    if not distance_cut:
        near = np.ones(len(pv), dtype=bool)
    order = np.lexsort((pm[near], pv[near]))
    return pv[near][order], pm[near][order], own


def muscle_table(muscles: MuscleSet) -> dict[str, np.ndarray]:
    """Per-muscle constants in the form a step uses (float32, v1 float64).

    rf2 = Rf^2, cos2 = cos^2(Omega), nfin = -(pi/2)/Rs, fout = (pi/2)/(Rf - Rs), ang = (pi/2)/Omega,
    axis = the unit vector v2 -> v1 (negated, so that (p -> v1).axis is (v1 -> p).(v1 -> v2)/|v1 v2|).
    """
    rs, rf, om = muscles.rs, muscles.rf, muscles.omega
    table = {"rf2": rf * rf, "cos2": np.cos(om) ** 2, "rs": rs, "nfin": -(np.pi / 2) / rs,
             "fout": (np.pi / 2) / (rf - rs), "ang": (np.pi / 2) / om, "k": muscles.k, "axis": -unit_axes(muscles)}
    table = {name: values.astype(F32) for name, values in table.items()}
    table["v1"] = muscles.v1.astype(np.float64)
    return table


def rest_field(muscles: MuscleSet, pv: np.ndarray, pm: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(3, P) displacement of point pv[i] by muscle pm[i] per unit of contraction, at ``points``.

    The formulas of the module docstring in float64, zero outside the zone. A step from the rest
    positions is this field times the increments, since the positions it is evaluated at do not
    depend on them: ``MuscleStage`` keeps it as one sparse matrix for the solve's first step.
    """
    to_v1 = muscles.v1[pm] - points[pv]
    d2 = np.einsum("ij,ij->i", to_v1, to_v1)
    dist = np.sqrt(d2)
    axis = unit_axes(muscles)[pm]
    along = -np.einsum("ij,ij->i", to_v1, axis)                # (v1 -> p) . (v1 -> v2) / |v1 v2|
    omega, rs, rf = muscles.omega[pm], muscles.rs[pm], muscles.rf[pm]
    inside = (d2 <= rf * rf) & (along * np.abs(along) >= np.cos(omega) ** 2 * d2) & (dist > 0.0)
    safe = np.where(inside, dist, 1.0)
    cos_a = np.clip(along / safe, -1.0, 1.0)
    angular = cos_a * np.cos(np.arccos(cos_a) / omega * (np.pi / 2))
    radial = np.cos(np.where(dist <= rs, (1.0 - dist / rs), (dist - rs) / (rf - rs)) * (np.pi / 2))
    scale = np.where(inside, muscles.k[pm] * angular * radial / safe, 0.0)
    return (to_v1 * scale[:, None]).T


class PairBlock:
    """A set of (muscle, vertex) pairs laid out for the vectorised step, with its scratch buffers.

    Layout: the U vertices that have pairs are sorted by how many they have, most first (then by
    index); layer j holds the j-th muscle of every vertex with more than j, so layer j covers the
    first n_j sorted vertices (n_0 >= n_1 >= ...). The layers are stored one after another in
    flat (P,) arrays of per-pair constants, so the zone test runs over exactly the P pairs with
    no padding; a step gathers the U positions once and forms p -> v1 with one slice operation
    per layer. The pairs inside a zone are then compacted (one ``take`` of the rows of a (13, P)
    table that hold p -> v1, the projection, D^2 and the constants the fall-off needs) and their
    displacements summed per vertex and coordinate with one ``bincount``.
    Buffers are allocated once; a lock makes concurrent solves of one rig safe. ``pv``, ``pm``
    must be sorted by vertex, then muscle.

    A few points with far more pairs than the rest (the lips' control points on the midline,
    which both sides' muscles reach) would add layers of a handful of pairs each, and every
    layer costs an array operation per step. So a vertex's pairs are cut into rows of at most
    ``cap`` (default: what 98% of the vertices need) and the rows are layered as above; the sum
    per vertex gathers a vertex's rows together again.
    """

    # per pair, set from _CONSTANTS in __init__ (see pair_constants)
    rf2: np.ndarray
    cos2: np.ndarray
    rs: np.ndarray
    nfin: np.ndarray
    fout: np.ndarray
    ang: np.ndarray

    def __init__(self, table: dict[str, np.ndarray], pv: np.ndarray, pm: np.ndarray,
                 cap: int | None = None) -> None:
        self.size = len(pv)
        self._lock = threading.Lock()
        if not self.size:
            return
        vertices, first, counts = np.unique(pv, return_index=True, return_counts=True)
        cap = int(np.ceil(np.percentile(counts, 98))) if cap is None else int(cap)
        cap = max(cap, 1)
        chunks = -(-counts // cap)
        chunk = np.arange(int(chunks.sum())) - np.repeat(np.cumsum(chunks) - chunks, chunks)
        row_vertex = np.repeat(vertices, chunks)
        row_first = np.repeat(first, chunks) + chunk * cap
        row_count = np.minimum(np.repeat(counts, chunks) - chunk * cap, cap)
        order = np.argsort(-row_count, kind="stable")
        self.vertices = row_vertex[order]              # one per row; a vertex may have several
        counts, first, chunk = row_count[order], row_first[order], chunk[order]
        self._extra = np.flatnonzero(chunk > 0)        # rows past their vertex's first
        self.widths = [int(np.count_nonzero(counts > j)) for j in range(int(counts[0]))]
        self.offsets = np.concatenate([[0], np.cumsum(self.widths)]).astype(int).tolist()
        pair = np.concatenate([first[:n] + j for j, n in enumerate(self.widths)])
        muscle = pm[pair]
        for name in _CONSTANTS:
            setattr(self, name, table[name][muscle])
        self.k = table["k"][muscle]
        self.muscle_of = muscle
        self.vertex_of = np.concatenate([self.vertices[:n] for n in self.widths]).astype(np.intp)
        # (3, P) flat (x, y, z) index of each pair's vertex, as int32 (half the bytes of intp)
        self._flat_of = (3 * self.vertex_of[None, :] + np.arange(3)[:, None]).astype(np.int32)
        self._keys = np.empty(3 * self.size, np.int32)
        self.v1 = np.ascontiguousarray(table["v1"][muscle].T.astype(F32))
        # One (13, P) table per block, a row per quantity: the muscle axis (3 rows, constant),
        # p -> v1 (3, rewritten every step), (v1 -> p).axis and D^2 (written from those), then
        # the constants the in-zone pairs need. Rows 0-5 as (2, 3, P) times p -> v1 give the
        # products for the projection and D^2 in one operation; rows 3-12 are what the pairs
        # inside a zone need, compacted by one gather.
        self._table = np.empty((_ROWS, self.size), F32)
        self._table[:3] = table["axis"][muscle].T
        for row, values in enumerate((self.rs, self.nfin, self.fout, self.ang, self.k), start=8):
            self._table[row] = values
        # One scratch arena for a step, its parts reused as they fall out of use (fewer distinct
        # bytes per step, so more of the step stays in cache): the (2, 3, P) products, then the
        # zone test's two float rows and two masks over the products' first rows, then the
        # in-zone pairs' 14 rows of at most P values each.
        self._arena = np.empty(14 * self.size, F32)
        self._products = self._arena[:6 * self.size].reshape(2, 3, self.size)
        self._f = [self._arena[:self.size], self._arena[self.size:2 * self.size]]
        masks = self._arena[2 * self.size:3 * self.size].view(bool)
        self._m = [masks[:self.size], masks[self.size:2 * self.size]]
        self._scratch = self._arena
        self._flat = (3 * self.vertices[None, :] + np.arange(3)[:, None]).astype(np.intp)  # (3, U)
        self._p64 = np.empty((3, len(self.vertices)))
        self._p = np.empty((3, len(self.vertices)), F32)

    def add_displacement(self, positions: np.ndarray, amounts: np.ndarray | float, delta: np.ndarray,
                         active: np.ndarray | None = None) -> None:
        """Add into ``delta`` (N, 3) the displacement for the increments ``amounts``.

        ``amounts`` is (K,) per muscle, or one number when every muscle that moves advances by
        the same increment (the common case, no gather). ``active`` (K,) bool, if given, leaves
        the other muscles' pairs out at the zone test, so they cost nothing past it.
        ``positions`` and ``delta`` are C-contiguous float64 (N, 3).
        """
        if not self.size:
            return
        with self._lock:
            self._step(positions, amounts, delta, active)

    def _step(self, positions: np.ndarray, amounts: np.ndarray | float, delta: np.ndarray,
              active: np.ndarray | None = None) -> None:
        table, (t1, t2), (mask, m2) = self._table, self._f, self._m
        d, sums = table[3:6], table[6:8]
        p, v1, offsets = self._p, self.v1, self.offsets
        positions.reshape(-1).take(self._flat, out=self._p64, mode="wrap")  # (3, U) sorted vertices
        np.copyto(p, self._p64, casting="same_kind")
        for j, n in enumerate(self.widths):                                 # p -> v1, layer by layer
            np.subtract(v1[:, offsets[j]:offsets[j + 1]], p[:, :n], out=d[:, offsets[j]:offsets[j + 1]])
        products = self._products
        np.multiply(d, table[:6].reshape(2, 3, -1), out=products)
        np.add(products[:, 0], products[:, 1], out=sums)
        sums += products[:, 2]
        dot, d2 = sums                                  # (v1 -> p).axis (axis stored negated) and D^2
        # In the zone: D^2 <= Rf^2 and alpha <= Omega, i.e. dot >= 0 and dot^2 >= cos^2(Omega) D^2,
        # tested together as dot |dot| >= cos^2(Omega) D^2 (the right side is never negative).
        np.less_equal(d2, self.rf2, out=mask)
        np.abs(dot, out=t1)
        t1 *= dot
        np.multiply(self.cos2, d2, out=t2)
        np.greater_equal(t1, t2, out=m2)
        mask &= m2
        if active is not None:
            mask &= active.take(self.muscle_of, out=m2, mode="wrap")
        inside = np.flatnonzero(mask)          # about a quarter of the candidates at a time:
        n = len(inside)                        # the rest of the step runs over those alone
        if not n:
            return
        buf = self._scratch
        got = table[3:].take(inside, axis=1, out=buf[:10 * n].reshape(10, n), mode="wrap")
        moved, (cos_a, dist, rs, nfin, fout, ang, k) = got[:3], got[3:]
        np.sqrt(dist, out=dist)
        inv = np.add(dist, _TINY, out=buf[10 * n:11 * n])
        np.divide(_ONE, inv, out=inv)
        cos_a *= inv                                   # >= 0 in the zone; <= 1 up to rounding
        np.minimum(cos_a, _ONE, out=cos_a)
        angular = np.arccos(cos_a, out=buf[11 * n:12 * n])                  # alpha
        angular *= ang
        np.cos(angular, out=angular)
        angular *= cos_a                                                    # A
        x = np.subtract(dist, rs, out=buf[12 * n:13 * n])                   # R = cos(|t|) with t
        t = np.multiply(x, fout, out=buf[13 * n:14 * n])                    # the fall-off argument
        np.multiply(x, nfin, out=x)                                         # of whichever side D
        radial = np.maximum(x, t, out=x)                                    # is on
        np.cos(radial, out=radial)
        w = t
        if isinstance(amounts, np.ndarray):
            np.multiply(k, amounts.astype(F32)[self.muscle_of[inside]], out=w)
        else:
            np.multiply(k, F32(amounts), out=w)
        w *= angular
        w *= radial
        w *= inv
        moved *= w
        # summed per vertex and coordinate in one bincount over the flat (x, y, z) indices
        flat = self._flat_of.take(inside, axis=1, out=self._keys[:3 * n].reshape(3, n), mode="wrap")
        delta.reshape(-1)[...] += np.bincount(flat.reshape(-1), weights=moved.reshape(-1), minlength=delta.size)


class MuscleStage(Stage):
    """The Waters vector muscles of a MuscleSet as one solver stage."""

    sees_auxiliary = True   # a control point of the lips moves like a vertex at its place

    def __init__(self, muscles: MuscleSet, vertices: np.ndarray, region: np.ndarray,
                 extra_motion: np.ndarray | None = None, distance_cut: bool = True,
                 aux_regions: np.ndarray | None = None, skip: np.ndarray | None = None) -> None:
        self.muscles = muscles
        self.names = muscles.names
        self.low = np.zeros(len(muscles))
        self.high = np.ones(len(muscles))
        self.pv, self.pm, self._own_bound = candidate_pairs(muscles, vertices, region, extra_motion,
                                                             distance_cut, aux_regions, skip)
        self._table = muscle_table(muscles)
        self.full = PairBlock(self._table, self.pv, self.pm)
        self._rest = vertices
        field = rest_field(muscles, self.pv, self.pm, np.asarray(vertices, dtype=np.float64))
        used = np.flatnonzero(np.any(field != 0.0, axis=0))
        rows = (3 * self.pv[used][None, :] + np.arange(3)[:, None]).ravel()
        self._at_rest = sp.csr_matrix((field[:, used].ravel(), (rows, np.tile(self.pm[used], 3))),
                                      shape=(3 * len(vertices), len(muscles)))

    @property
    def n_pairs(self) -> int:
        return len(self.pv)

    def motion_bound(self) -> np.ndarray:
        return self._own_bound

    def add_rest_step(self, rest: np.ndarray, done: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                      only: int | None = None, target: np.ndarray | None = None) -> None:
        """A step from the rest positions the stage was built on: the rest field times the
        increments, one sparse product (the zone tests and fall-offs at rest are rig data)."""
        if rest is not self._rest and not (rest.shape == self._rest.shape and np.array_equal(rest, self._rest)):
            self.add_step(rest, done, amounts, delta, only, target)
            return
        if only is not None:
            one = np.zeros(len(amounts))
            one[only] = amounts[only]
            amounts = one
        delta.reshape(-1)[...] += self._at_rest @ amounts

    def add_step(self, positions: np.ndarray, done: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                 only: int | None = None, target: np.ndarray | None = None) -> None:
        self.add_displacement(positions, amounts, delta, only)

    def add_displacement(self, positions: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                         only: int | None = None) -> None:
        # the increments as Python floats: for a few dozen muscles that is cheaper than the
        # handful of small array operations it replaces, once per step
        step: float | np.ndarray
        if only is not None:
            step = float(amounts[only])
            if not step:
                return
            active = np.zeros(len(amounts), dtype=bool)
            active[only] = True
            self.full.add_displacement(positions, step, delta, active)
            return
        values = amounts.tolist()
        moving = [a for a in values if a]
        if not moving:
            return
        step = moving[0] if moving.count(moving[0]) == len(moving) else amounts
        self.full.add_displacement(positions, step, delta, None if len(moving) == len(values) else amounts != 0.0)
