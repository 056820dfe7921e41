"""The eyelid stage's array work, on index sets precomputed once, with scratch buffers.

Three kernels, each over its own set of vertices in (3, n) layout (coordinates gathered with one
``take`` from the flat positions, motion added back with one indexed addition):

- ``LidPose``: the lid vertices posed from their rest positions (pose.py), including the
  sphincter's share on them, which is a fixed field at rest times the squeeze;
- ``SqueezeZone``: Waters' sphincter on the skin around the lids, at the current positions;
- ``EyeballGuard``: push vertices that would end inside an eyeball back out.

Each is a fixed short sequence of numpy operations writing into buffers allocated here (no
Python loop over vertices); the stage holds a lock around them, so concurrent solves of one rig
stay correct.
Gathers into those buffers use ``take(..., mode="wrap")``: the default mode copies ``out``
first (the indices are valid by construction, so the values are the same).
"""

from __future__ import annotations

import numpy as np


def flat_index(vertices: np.ndarray) -> np.ndarray:
    """(3, n) indices of the x, y, z of ``vertices`` in a flattened (N, 3) array."""
    return (3 * np.asarray(vertices, dtype=np.intp)[None, :] + np.arange(3)[:, None]).astype(np.intp)


class LidPose:
    """Lid vertices posed in hinge coordinates from their rest coordinates.

    Per vertex: slot (which lid's turn), eye (which closing and squeeze), rest (rho, phi) about
    the hinge, weight * shape (radians of turn per unit of the lid's turn), weight * share * rho
    gap (cm per unit of closing) and the sphincter's motion at rest per unit of squeeze, F. At
    levels with lid turns T (4,), closings C (2,) and squeezes Q (2,) a vertex sits at

        rho = rho0 + C[eye] lift,  phi = phi0 + T[slot] turn,
        (x, y, z) = (x0, centre + rho (sin phi, cos phi)) + Q[eye] F

    (the hinge is parallel to x). The sphincter's share is taken at rest because nothing but this
    stage moves a lid vertex; so the lid pose is a closed-form function of the levels. A call adds
    the difference between the poses at two sets of levels (the stage places the whole pose in a
    run's first step, see ``EyelidStage.add_step``); the pose it starts from is kept from the
    previous call (one array keyed by its levels, a pure function's memo). Because every call adds
    a difference of poses, a lid vertex ends exactly at the pose of the final levels, however the
    motion was split.
    """

    def __init__(self, vertices, centres, rest, slot, eye, turn, lift, field) -> None:
        self.vertices = np.asarray(vertices, dtype=np.intp)
        self.flat = flat_index(self.vertices)
        n = len(self.vertices)
        rest = np.asarray(rest, np.float64)
        rel = rest - np.asarray(centres, np.float64)
        self.centre_yz = np.ascontiguousarray(np.asarray(centres, np.float64)[:, 1:].T)
        self.rho0 = np.hypot(rel[:, 1], rel[:, 2])
        self.phi0 = np.arctan2(rel[:, 1], rel[:, 2])
        self.rest = np.ascontiguousarray(rest.T)
        self.slot, self.eye = np.asarray(slot, np.intp), np.asarray(eye, np.intp)
        self.turn, self.lift = np.asarray(turn, np.float64), np.asarray(lift, np.float64)
        self.field = np.ascontiguousarray(np.asarray(field, np.float64).T)              # (3, n)
        self._poses = [np.empty((3, n)), np.empty((3, n))]
        self._key: bytes | None = None        # levels of the pose in _poses[0]
        self._b = [np.empty(n) for _ in range(2)]
        self._f = np.empty((3, n))
        self._m = np.empty((3, n))

    def pose(self, turns: np.ndarray, closes: np.ndarray, squeezes: np.ndarray, out: np.ndarray) -> np.ndarray:
        """(3, n) positions of the lid vertices for lid turns (4,), closings (2,) and squeezes
        (2,); the rest positions themselves, bit for bit, when all of them are zero."""
        if not (any(turns.tolist()) or any(closes.tolist())):
            np.copyto(out, self.rest)
        else:
            phi, rho = self._b
            turns.take(self.slot, out=phi, mode="wrap")
            phi *= self.turn
            phi += self.phi0
            closes.take(self.eye, out=rho, mode="wrap")
            rho *= self.lift
            rho += self.rho0
            out[0] = self.rest[0]
            np.sin(phi, out=out[1])
            np.cos(phi, out=out[2])
            out[1:] *= rho
            out[1:] += self.centre_yz
        if any(squeezes.tolist()):
            squeezes.take(self.eye, out=self._b[0], mode="wrap")
            np.multiply(self.field, self._b[0], out=self._f)
            out += self._f
        return out

    def __call__(self, start: tuple, end: tuple, flat: np.ndarray) -> None:
        """Add to ``flat`` (3N,) the lid motion from the pose at ``start`` to the pose at ``end``,
        each given as (key of the levels, turns (4,), closings (2,), squeezes (2,))."""
        if not len(self.vertices):
            return
        before, after = self._poses
        if self._key != start[0]:
            self.pose(start[1], start[2], start[3], before)
        self.pose(end[1], end[2], end[3], after)
        np.subtract(after, before, out=self._m)
        flat[self.flat] += self._m
        self._poses.reverse()                 # the end pose is the next call's start
        self._key = end[0]


class SqueezeZone:
    """Sphincter vertices off the lids and their constants (see ``sphincter.py``).

    Per vertex: eye, zone centre (x, y), the two factors that give dx / l for the side dx is on
    (dx a + |dx| b), 1 / vertical half-axis, the ring's slope and offset, the in-plane gain and
    the bulge. The motion is written into one (3, n) buffer and added with one indexed addition.
    """

    def __init__(self, vertices, eye, centre, a, b, inverse_vertical, inner, gain, bulge) -> None:
        self.vertices = np.asarray(vertices, dtype=np.intp)
        self.flat = flat_index(self.vertices)
        self.eye = np.asarray(eye, np.intp)
        self.centre = np.ascontiguousarray(np.asarray(centre, np.float64).T)              # (2, n)
        self.a, self.b = np.asarray(a, np.float64), np.asarray(b, np.float64)
        self.iv = np.asarray(inverse_vertical, np.float64)
        inner = np.asarray(inner, np.float64)
        self.slope = 1.0 / (1.0 - inner)                        # u = (r - inner) / (1 - inner)
        self.offset = -inner / (1.0 - inner)
        self.gain = -16.0 * np.asarray(gain, np.float64)        # towards the centre; 16: the bump's scale
        self.bulge = -16.0 * np.asarray(bulge, np.float64)      # times min(dy, 0) < 0: forward
        n = len(self.vertices)
        self._m = np.empty((3, n))
        self._b = [np.empty(n) for _ in range(3)]
        # the vertices come eye by eye (right, then left): per-eye increments are then two scalar
        # products (one when both eyes move alike) instead of a gather and a product
        self._split = int(np.searchsorted(self.eye, 1)) if np.all(np.diff(self.eye) >= 0) \
            and set(self.eye.tolist()) <= {0, 1} else None

    def _per_eye(self, values: np.ndarray, amounts: np.ndarray, out: np.ndarray) -> np.ndarray:
        """``out`` = ``values`` (..., n) times each vertex's eye's increment of ``amounts`` (2,)."""
        split = self._split
        if split is None:
            return np.multiply(values, amounts.take(self.eye), out=out)
        right, left = amounts.tolist()
        if right == left:
            return np.multiply(values, right, out=out)
        np.multiply(values[..., :split], right, out=out[..., :split])
        np.multiply(values[..., split:], left, out=out[..., split:])
        return out

    def rest(self, points: np.ndarray) -> None:
        """Keep the motion per unit of squeeze at ``points`` (3N,), the rest positions: a step
        from there is that field times the increments (``at_rest``)."""
        self._rest_xyz = points.take(self.flat)
        unit = np.zeros_like(points)
        self(points, np.ones(2), unit)
        self._rest_field = unit.take(self.flat)
        self._scaled = np.empty_like(self._rest_field)

    def at_rest(self, points: np.ndarray, amounts: np.ndarray, flat: np.ndarray) -> None:
        """As a call, for a step from the rest positions given to ``rest`` (checked on the zone's
        vertices, the only ones the motion depends on; otherwise the full evaluation)."""
        if not len(self.vertices):
            return
        if not (points.take(self.flat, mode="wrap") == self._rest_xyz).all():
            self(points, amounts, flat)
            return
        flat[self.flat] += self._per_eye(self._rest_field, amounts, self._scaled)

    def __call__(self, points: np.ndarray, amounts: np.ndarray, flat: np.ndarray) -> None:
        """Add to ``flat`` the sphincter motion at ``points`` for increments ``amounts`` (2,) per eye."""
        if not len(self.vertices):
            return
        m = self._m
        d = m[:2]
        points.take(self.flat[:2], out=d, mode="wrap")
        d -= self.centre
        dx, dy = d
        r, f, c = self._b
        np.abs(dx, out=c)
        c *= self.b
        np.multiply(dx, self.a, out=f)
        f += c                                                      # dx / l
        np.multiply(f, f, out=r)
        np.multiply(dy, self.iv, out=m[2])                          # dy / vertical
        np.multiply(m[2], m[2], out=c)
        r += c
        np.sqrt(r, out=r)                                           # the zone's radius
        np.multiply(r, self.slope, out=f)                           # the bump (u (1 - u))^2
        f += self.offset
        np.maximum(f, 0.0, out=f)
        np.minimum(f, 1.0, out=f)
        np.multiply(f, f, out=c)
        f -= c
        f *= f
        self._per_eye(f, amounts, f)                                # c f / 16
        r += 1e-12
        f /= r
        m[2] *= f                                                   # c f dy / (vertical r) / 16
        np.minimum(m[2], 0.0, out=m[2])
        m[2] *= self.bulge
        f *= self.gain
        d *= f
        flat[self.flat] += m


class EyeballGuard:
    """Vertices that could come within ``radius`` of their eye centre."""

    def __init__(self, vertices, centres, radius: float) -> None:
        self.vertices = np.asarray(vertices, dtype=np.intp)
        self.flat = flat_index(self.vertices)
        self.centres = np.ascontiguousarray(np.asarray(centres, np.float64).T)
        self.radius = float(radius)
        n = len(self.vertices)
        self._p = np.empty((3, n))
        self._d = np.empty((3, n))
        self._r2 = np.empty(n)

    def __call__(self, points: np.ndarray, flat: np.ndarray) -> None:
        """Add to ``flat`` the radial push that keeps points + flat at least ``radius`` out."""
        if not len(self.vertices):
            return
        ahead = points.take(self.flat, out=self._p, mode="wrap")
        ahead += flat.take(self.flat, out=self._d, mode="wrap")
        ahead -= self.centres
        r2 = np.multiply(ahead[0], ahead[0], out=self._r2)       # three products beat einsum here
        r2 += ahead[1] * ahead[1]
        r2 += ahead[2] * ahead[2]
        inside = self._r2 < self.radius * self.radius
        if inside.any():
            push = ahead[:, inside] * (self.radius / np.sqrt(self._r2[inside]) - 1.0)
            flat[self.flat[:, inside]] += push
