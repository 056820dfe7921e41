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


class LidTurn:
    """Lid vertices: slot (which lid's turn), eye (which closing), weight*shape, weight*share*gap."""

    def __init__(self, vertices, centres, slot, eye, turn, lift) -> None:
        self.vertices = np.asarray(vertices, dtype=np.intp)
        self.flat = flat_index(self.vertices)
        self.flat_yz = np.ascontiguousarray(self.flat[1:])
        n = len(self.vertices)
        self.centre_yz = np.ascontiguousarray(np.asarray(centres, np.float64)[:, 1:].T)
        self.slot, self.eye = np.asarray(slot, np.intp), np.asarray(eye, np.intp)
        self.turn, self.lift = np.asarray(turn, np.float64), np.asarray(lift, np.float64)
        self._sign = np.array([[1.0], [-1.0]])
        self._yz = np.empty((2, n))
        self._m = np.empty((2, n))
        self._t = np.empty((2, n))
        self._b = [np.empty(n) for _ in range(4)]

    def __call__(self, points: np.ndarray, turns: np.ndarray, closes: np.ndarray, flat: np.ndarray) -> None:
        """Add to ``flat`` (3N,) the motion of the lid set at ``points`` (3N,) for turn and closing
        changes ``turns`` (4,) [right upper, right lower, left upper, left lower] and ``closes`` (2,).

        In the (y, z) plane about the hinge: (y, z) -> k R(angle) (y, z), k = (rho + drho) / rho,
        written as the motion (y A + z B, z A - y B) with A = k cos - 1, B = k sin.
        """
        if not len(self.vertices):
            return
        yz = points.take(self.flat_yz, out=self._yz)
        yz -= self.centre_yz
        angle, scale, c, s = self._b
        np.take(turns, self.slot, out=angle)
        angle *= self.turn
        np.take(closes, self.eye, out=scale)
        scale *= self.lift
        scale /= np.hypot(yz[0], yz[1], out=c)
        scale += 1.0
        np.cos(angle, out=c)
        np.sin(angle, out=s)
        c *= scale
        c -= 1.0
        s *= scale
        m = np.multiply(yz, c, out=self._m)                          # (y A, z A)
        t = np.multiply(s, self._sign, out=self._t)                  # (B, -B)
        t *= yz[::-1]                                                # (z B, -y B)
        m += t
        flat[self.flat_yz] += m


class SqueezeZone:
    """Sphincter vertices: eye, zone centre (x, y), 1 / half-axes, inner radius, gain and bulge."""

    def __init__(self, vertices, eye, centre, inverse_axes, inner, gain, bulge) -> None:
        self.vertices = np.asarray(vertices, dtype=np.intp)
        self.flat = flat_index(self.vertices)
        self.flat_xy = np.ascontiguousarray(self.flat[:2])
        n = len(self.vertices)
        self.eye = np.asarray(eye, np.intp)
        self.centre = np.ascontiguousarray(np.asarray(centre, np.float64).T)          # (2, n)
        self.inverse_axes = np.ascontiguousarray(np.asarray(inverse_axes, np.float64).T)
        inner = np.asarray(inner, np.float64)
        self.slope = np.pi / (1.0 - inner)                   # f = sin^2(slope r + offset) on the ring
        self.offset = -self.slope * inner
        self.gain, self.bulge = np.asarray(gain, np.float64), np.asarray(bulge, np.float64)
        self._d = np.empty((2, n))
        self._q = np.empty((2, n))
        self._b = [np.empty(n) for _ in range(3)]

    def __call__(self, points: np.ndarray, amounts: np.ndarray, flat: np.ndarray) -> None:
        """Add to ``flat`` the sphincter motion at ``points`` for increments ``amounts`` (2,) per eye."""
        if not len(self.vertices):
            return
        d = points.take(self.flat_xy, out=self._d)
        d -= self.centre                                            # (dx, dy)
        q = np.multiply(d, self.inverse_axes, out=self._q)
        r, f, u = self._b
        np.hypot(q[0], q[1], out=r)
        np.multiply(r, self.slope, out=f)
        f += self.offset
        np.clip(f, 0.0, np.pi, out=f)
        np.sin(f, out=f)
        f *= f
        f *= np.take(amounts, self.eye, out=u)                      # c f(r)
        np.maximum(r, 1e-12, out=r)
        np.divide(f, r, out=u)
        u *= self.gain
        d *= u
        flat[self.flat_xy] -= d
        f *= self.bulge
        flat[self.flat[2]] += f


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
