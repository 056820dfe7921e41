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
    """Sphincter vertices: eye, zone centre (x, y), 1 / half-axes, inner radius, gain and bulge.

    The vertices of the right eye come first, then the left eye's (``split``), so the per-eye
    increments scale two slices. The motion is written into one (3, n) buffer and added with one
    indexed addition.
    """

    def __init__(self, vertices, eye, centre, inverse_axes, inner, gain, bulge) -> None:
        order = np.argsort(np.asarray(eye), kind="stable")
        self.vertices = np.asarray(vertices, dtype=np.intp)[order]
        self.flat = flat_index(self.vertices)
        self.split = int(np.count_nonzero(np.asarray(eye) == 0))
        n = len(self.vertices)
        self.centre = np.ascontiguousarray(np.asarray(centre, np.float64)[order].T)       # (2, n)
        self.inverse_axes = np.ascontiguousarray(np.asarray(inverse_axes, np.float64)[order].T)
        inner = np.asarray(inner, np.float64)[order]
        self.slope = 1.0 / (1.0 - inner)                      # u = (r - inner) / (1 - inner)
        self.offset = -inner / (1.0 - inner)
        self.gain = -np.asarray(gain, np.float64)[order]      # negative: towards the centre
        self.bulge = -np.asarray(bulge, np.float64)[order]    # negative: times dy / ly < 0 below
        self._m = np.empty((3, n))
        self._q = np.empty((2, n))
        self._b = [np.empty(n) for _ in range(2)]

    def __call__(self, points: np.ndarray, amounts: np.ndarray, flat: np.ndarray) -> None:
        """Add to ``flat`` the sphincter motion at ``points`` for increments ``amounts`` (2,) per eye."""
        if not len(self.vertices):
            return
        m = self._m
        d = m[:2]
        points.take(self.flat[:2], out=d)
        d -= self.centre                                            # (dx, dy)
        q = np.multiply(d, self.inverse_axes, out=self._q)          # (dx / lx, dy / ly)
        r, u = self._b
        np.multiply(q[0], q[0], out=r)
        np.multiply(q[1], q[1], out=u)
        r += u
        np.sqrt(r, out=r)                                           # elliptical radius
        np.multiply(r, self.slope, out=u)
        u += self.offset
        np.maximum(u, 0.0, out=u)
        np.minimum(u, 1.0, out=u)                                   # u across the ring
        np.multiply(u, u, out=m[2])
        u -= m[2]
        u *= u                                                      # f / 16 = (u (1 - u))^2
        right, left = amounts.tolist()
        u[:self.split] *= 16.0 * right
        u[self.split:] *= 16.0 * left                               # c f
        r += 1e-12
        u /= r                                                      # c f / r
        q[1] *= u                                                   # c f dy / (ly r)
        u *= self.gain
        d *= u                                                      # -k c f (dx, dy) / (r sqrt(lx ly))
        np.minimum(q[1], 0.0, out=m[2])
        m[2] *= self.bulge                                          # forward, below the centre only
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
