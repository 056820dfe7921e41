"""The eyelid stage's per-step array work, on index sets precomputed once, with scratch buffers.

Three kernels, each over its own set of vertices in (3, n) layout (coordinates gathered with one
``take`` from the flat positions, motion added back with one indexed addition per coordinate):

- ``LidTurn``: turn lid vertices about their eye's hinge and move them off it (pose.py);
- ``SqueezeZone``: Waters' sphincter on the skin around the eyes (sphincter.py);
- ``EyeballGuard``: push vertices that would end the step inside an eyeball back out.

A step is a fixed short sequence of numpy operations writing into buffers allocated here (no
Python loop over vertices, no temporaries beyond a few small ones); the stage holds a lock
around them, so concurrent solves of one rig stay correct.
"""

from __future__ import annotations

import numpy as np



def flat_index(vertices: np.ndarray) -> np.ndarray:
    """(3, n) indices of the x, y, z of ``vertices`` in a flattened (N, 3) array."""
    return (3 * np.asarray(vertices, dtype=np.intp)[None, :] + np.arange(3)[:, None]).astype(np.intp)


class LidPose:
    """Lid vertices posed in hinge coordinates from their rest coordinates.

    Per vertex: slot (which lid's turn), eye (which closing), rest (rho, phi) about the hinge,
    weight * shape (radians of turn per unit of the lid's turn) and weight * share * rho gap (cm
    per unit of closing). At levels with lid turns T (4,) and closings C (2,) a vertex sits at

        rho = rho0 + C[eye] lift,  phi = phi0 + T[slot] turn,  (y, z) = centre + rho (sin phi, cos phi)

    (x never changes: the hinge is parallel to x). A step adds the difference between the poses
    at its end and at its start (the stage places the whole pose in a run's first step, see
    ``EyelidStage.add_step``); the pose at the start is kept from the previous call (one array,
    keyed by the levels it is for, a pure function's memo). Because every call adds a difference
    of poses, a lid vertex ends exactly at the pose of the final levels (plus whatever else moved
    it), however the motion was split.
    """

    def __init__(self, vertices, centres, rest, slot, eye, turn, lift) -> None:
        self.vertices = np.asarray(vertices, dtype=np.intp)
        self.flat_yz = np.ascontiguousarray(flat_index(self.vertices)[1:])
        n = len(self.vertices)
        rel = np.asarray(rest, np.float64) - np.asarray(centres, np.float64)
        self.centre_yz = np.ascontiguousarray(np.asarray(centres, np.float64)[:, 1:].T)
        self.rho0 = np.hypot(rel[:, 1], rel[:, 2])
        self.phi0 = np.arctan2(rel[:, 1], rel[:, 2])
        self.rest_yz = np.ascontiguousarray(np.asarray(rest, np.float64)[:, 1:].T)
        self.slot, self.eye = np.asarray(slot, np.intp), np.asarray(eye, np.intp)
        self.turn, self.lift = np.asarray(turn, np.float64), np.asarray(lift, np.float64)
        self._poses = [np.empty((2, n)), np.empty((2, n))]
        self._key: bytes | None = None        # levels of the pose in _poses[0]
        self._b = [np.empty(n) for _ in range(2)]
        self._m = np.empty((2, n))

    def pose(self, turns: np.ndarray, closes: np.ndarray, out: np.ndarray) -> np.ndarray:
        """(2, n) y, z of the lid vertices for lid turns (4,) and closings (2,); the rest
        positions themselves, bit for bit, when there is no turn and no closing."""
        if not (any(turns.tolist()) or any(closes.tolist())):
            np.copyto(out, self.rest_yz)
            return out
        phi, rho = self._b
        turns.take(self.slot, out=phi)
        phi *= self.turn
        phi += self.phi0
        closes.take(self.eye, out=rho)
        rho *= self.lift
        rho += self.rho0
        np.sin(phi, out=out[0])
        np.cos(phi, out=out[1])
        out *= rho
        out += self.centre_yz
        return out

    def __call__(self, start: tuple[bytes, np.ndarray, np.ndarray], end: tuple[bytes, np.ndarray, np.ndarray],
                 flat: np.ndarray) -> None:
        """Add to ``flat`` (3N,) the lid motion from the pose at ``start`` to the pose at ``end``,
        each given as (key of the levels, turns (4,), closings (2,)); a rest pose has no turns."""
        if not len(self.vertices):
            return
        before, after = self._poses
        if self._key != start[0]:
            self.pose(start[1], start[2], before)
        self.pose(end[1], end[2], after)
        np.subtract(after, before, out=self._m)
        flat[self.flat_yz] += self._m
        self._poses.reverse()                 # the end pose is the next step's start
        self._key = end[0]


class SqueezeZone:
    """Sphincter vertices and their constants (see ``sphincter.py`` for the formulas).

    Per vertex: eye, zone centre (x, y), the two factors that give dx / l for the side dx is on
    (dx a + |dx| b), 1 / vertical half-axis, the ring's slope and offset, the in-plane gain and
    bulge times (1 - lid weight), and the horizontal gain times the lid weight. The lid vertices
    come first (``lids`` of them), so the horizontal part runs on a slice. The motion is written
    into one (3, n) buffer and added with one indexed addition.
    """

    def __init__(self, vertices, eye, centre, a, b, inverse_vertical, inner, gain, bulge, lid_weight) -> None:
        lid_weight = np.asarray(lid_weight, np.float64)
        order = np.argsort(lid_weight <= 0.0, kind="stable")
        self.lids = int(np.count_nonzero(lid_weight > 0.0))

        def arr(x):
            return np.ascontiguousarray(np.asarray(x, np.float64)[order])

        self.vertices = np.asarray(vertices, dtype=np.intp)[order]
        self.flat = flat_index(self.vertices)
        self.eye = np.asarray(eye, np.intp)[order]
        self.centre = np.ascontiguousarray(np.asarray(centre, np.float64)[order].T)       # (2, n)
        self.a, self.b, self.iv = arr(a), arr(b), arr(inverse_vertical)
        inner = arr(inner)
        self.slope = 1.0 / (1.0 - inner)                        # u = (r - inner) / (1 - inner)
        self.offset = -inner / (1.0 - inner)
        w = lid_weight[order]
        self.gain = -16.0 * arr(gain) * (1.0 - w)              # towards the centre; 16: the bump's scale
        self.bulge = -arr(bulge) * (1.0 - w)                   # times min(dy, 0) < 0: forward
        self.gain_x = -16.0 * (arr(gain) * w)[: self.lids]
        n = len(self.vertices)
        self._m = np.empty((3, n))
        self._b = [np.empty(n) for _ in range(4)]
        self._x = [np.empty(self.lids) for _ in range(3)]

    def _bump(self, r: np.ndarray, out: np.ndarray, scratch: np.ndarray, k: slice = slice(None)) -> np.ndarray:
        """(u (1 - u))^2 of u = (r - inner) / (1 - inner) clipped to [0, 1], into ``out``."""
        np.multiply(r, self.slope[k], out=out)
        out += self.offset[k]
        np.maximum(out, 0.0, out=out)
        np.minimum(out, 1.0, out=out)
        np.multiply(out, out, out=scratch)
        out -= scratch
        out *= out
        return out

    def __call__(self, points: np.ndarray, amounts: np.ndarray, flat: np.ndarray) -> None:
        """Add to ``flat`` the sphincter motion at ``points`` for increments ``amounts`` (2,) per eye."""
        if not len(self.vertices):
            return
        m = self._m
        d = m[:2]
        points.take(self.flat[:2], out=d)
        d -= self.centre
        dx, dy = d
        q0, r, f, c = self._b
        np.abs(dx, out=c)
        c *= self.b
        np.multiply(dx, self.a, out=q0)
        q0 += c                                                     # dx / l
        np.multiply(dy, self.iv, out=m[2])                          # dy / vertical
        np.multiply(q0, q0, out=r)
        np.multiply(m[2], m[2], out=c)
        r += c
        np.sqrt(r, out=r)                                           # the zone's radius
        self._bump(r, f, c)
        amounts.take(self.eye, out=c)
        f *= c                                                      # c f / 16
        r += 1e-12
        f /= r
        m[2] *= f                                                   # c f dy / (vertical r) / 16
        np.minimum(m[2], 0.0, out=m[2])
        m[2] *= self.bulge
        m[2] *= 16.0
        f *= self.gain                                              # in-plane, times (1 - w)
        dy *= f
        if self.lids:                                               # horizontal, on the zone's axis
            k = slice(0, self.lids)
            ra, fa, t = self._x
            np.abs(q0[k], out=ra)
            self._bump(ra, fa, t, k)
            fa *= c[k]
            ra += 1e-12
            fa /= ra
            fa *= self.gain_x
            f[k] += fa
        dx *= f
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
        ahead = points.take(self.flat, out=self._p)
        ahead += flat.take(self.flat, out=self._d)
        ahead -= self.centres
        np.einsum("ij,ij->j", ahead, ahead, out=self._r2)
        inside = self._r2 < self.radius * self.radius
        if inside.any():
            push = ahead[:, inside] * (self.radius / np.sqrt(self._r2[inside]) - 1.0)
            flat[self.flat[:, inside]] += push
