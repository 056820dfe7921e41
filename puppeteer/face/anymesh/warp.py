"""Warps from the default head's landmarks to another face's: a similarity and a thin-plate spline.

``Similarity.fit`` is Umeyama's closed form (1991): the scale, rotation and translation that take
one point set onto another in the least-squares sense. It orients an imported mesh (orient.py)
and places what lies far from the face (the jaw pivot), where only the overall size and pose of
the face say anything.

``ThinPlate.fit`` interpolates the landmarks exactly: f(p) = A p + b + sum_i w_i |p - c_i|, the
biharmonic spline of three dimensions (kernel r), with the side conditions that the w have no
affine part. It is the smoothest map through the landmarks (least bending energy), so points
between landmarks (muscle ends, the default head's vertices for the region transfer) land where
a face of the new proportions has them. With the default head's own landmarks as the target the
map is the identity to rounding (an affine map is a thin-plate spline with w = 0), which is why
the default rig rebuilt through this path deforms as before.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Similarity:
    """p -> scale * R p + t."""

    scale: float
    rotation: np.ndarray
    translation: np.ndarray

    @classmethod
    def fit(cls, source: np.ndarray, target: np.ndarray, with_scale: bool = True) -> "Similarity":
        """The least-squares similarity taking (K, 3) ``source`` onto ``target`` (proper rotation)."""
        src, dst = np.asarray(source, np.float64), np.asarray(target, np.float64)
        ms, md = src.mean(axis=0), dst.mean(axis=0)
        a, b = src - ms, dst - md
        u, sig, vt = np.linalg.svd(b.T @ a / len(src))
        d = np.ones(3)
        if np.linalg.det(u) * np.linalg.det(vt) < 0:
            d[2] = -1.0
        rot = u @ np.diag(d) @ vt
        var = (a * a).sum() / len(src)
        scale = float((sig * d).sum() / var) if with_scale else 1.0
        return cls(scale, rot, md - scale * rot @ ms)

    def __call__(self, points: np.ndarray) -> np.ndarray:
        p = np.asarray(points, dtype=np.float64)
        return self.scale * p @ self.rotation.T + self.translation


@dataclass(frozen=True)
class ThinPlate:
    """The 3-D thin-plate spline through (K, 3) ``centres`` -> their targets."""

    centres: np.ndarray
    weights: np.ndarray        # (K, 3)
    affine: np.ndarray         # (4, 3): rows x, y, z, 1

    @classmethod
    def fit(cls, source: np.ndarray, target: np.ndarray) -> "ThinPlate":
        c, t = np.asarray(source, np.float64), np.asarray(target, np.float64)
        k = len(c)
        kernel = np.linalg.norm(c[:, None] - c[None], axis=2)
        poly = np.column_stack([c, np.ones(k)])
        system = np.zeros((k + 4, k + 4))
        system[:k, :k], system[:k, k:], system[k:, :k] = kernel, poly, poly.T
        rhs = np.vstack([t, np.zeros((4, 3))])
        solution = np.linalg.solve(system, rhs)
        return cls(c, solution[:k], solution[k:])

    def __call__(self, points: np.ndarray) -> np.ndarray:
        p = np.asarray(points, dtype=np.float64)
        flat = p.reshape(-1, 3)
        out = flat @ self.affine[:3] + self.affine[3]
        for start in range(0, len(flat), 4096):              # bounded memory for dense meshes
            chunk = flat[start:start + 4096]
            out[start:start + 4096] += np.linalg.norm(chunk[:, None] - self.centres[None], axis=2) @ self.weights
        return out.reshape(p.shape)

    def jacobian(self, point: np.ndarray) -> np.ndarray:
        """(3, 3) derivative of the map at one point (its local stretch and turn)."""
        d = np.asarray(point, np.float64) - self.centres
        r = np.linalg.norm(d, axis=1)
        unit = np.divide(d, r[:, None], out=np.zeros_like(d), where=r[:, None] > 1e-12)
        return self.affine[:3].T + self.weights.T @ unit
