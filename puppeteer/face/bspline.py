"""Uniform cubic B-spline bases, periodic and open, as plain arrays (paper 2.2's lip surface).

A uniform cubic B-spline is a sum of shifted copies of one bell, the centred cubic B-spline
``bell(t)`` (support |t| < 2, C2 everywhere, the four bells over a point sum to one). A control
point j of a row of n sits at the centre (its Greville abscissa) of its bell:

- ``periodic``: n controls around a closed curve, u in [0, 1), control j at u = j / n; the bell
  of control j is evaluated at the wrapped distance n u - j. The lip surface runs this way round
  the mouth, so the corners are ordinary points of the surface rather than its edges.
- ``open``: n >= 4 controls across, v in [0, 1] covering the n - 3 inner spans, control i at
  v = (i - 1) / (n - 3). The first and last controls lie outside [0, 1] (the surface does not
  interpolate its edge rows; the least-squares fit places them).

Every basis matrix holds one row per parameter value and one column per control; a surface's
matrix is the row-wise Kronecker product of the two, so evaluating the surface at fixed (u, v) is
a single matrix product with the (nu * nv, 3) control points (index j * nv + i).
"""

from __future__ import annotations

import numpy as np


def bell(t: np.ndarray, derivative: int = 0) -> np.ndarray:
    """The centred uniform cubic B-spline (or its first or second derivative) at ``t``."""
    t = np.asarray(t, dtype=np.float64)
    a = np.abs(t)
    s = np.sign(t)
    inner, outer = a < 1.0, (a >= 1.0) & (a < 2.0)
    r = 2.0 - a
    if derivative == 0:
        return np.where(inner, (4.0 - 6.0 * a * a + 3.0 * a ** 3) / 6.0, np.where(outer, r ** 3 / 6.0, 0.0))
    if derivative == 1:
        return s * np.where(inner, (-12.0 * a + 9.0 * a * a) / 6.0, np.where(outer, -0.5 * r * r, 0.0))
    if derivative == 2:
        return np.where(inner, (-12.0 + 18.0 * a) / 6.0, np.where(outer, r, 0.0))
    raise ValueError(f"derivative {derivative} not supported; valid: 0, 1, 2")


def periodic_centres(n: int) -> np.ndarray:
    """(n,) u of the controls of a periodic row (their Greville abscissae)."""
    return np.arange(n) / n


def open_centres(n: int) -> np.ndarray:
    """(n,) v of the controls of an open row; the first is below 0, the last above 1."""
    if n < 4:
        raise ValueError(f"an open cubic row needs at least 4 controls, got {n}")
    return (np.arange(n) - 1.0) / (n - 3)


def periodic(u: np.ndarray, n: int, derivative: int = 0) -> np.ndarray:
    """(L, n) basis of a periodic row of n controls at parameters u (any real, period 1).

    Derivatives are with respect to u.
    """
    t = np.asarray(u, dtype=np.float64)[:, None] * n - np.arange(n)[None, :]
    t = (t + n / 2.0) % n - n / 2.0
    return bell(t, derivative) * float(n) ** derivative


def open_row(v: np.ndarray, n: int, derivative: int = 0) -> np.ndarray:
    """(L, n) basis of an open row of n controls at parameters v (meant for [0, 1]).

    Derivatives are with respect to v.
    """
    spans = n - 3
    t = (np.asarray(v, dtype=np.float64)[:, None] - open_centres(n)[None, :]) * spans
    return bell(t, derivative) * float(spans) ** derivative


def surface(u: np.ndarray, v: np.ndarray, nu: int, nv: int, du: int = 0, dv: int = 0) -> np.ndarray:
    """(L, nu * nv) basis of a surface periodic in u, open in v, at the L points (u, v).

    Column j * nv + i belongs to control (j, i). ``du``/``dv`` select partial derivatives.
    """
    bu = periodic(u, nu, du)
    bv = open_row(v, nv, dv)
    return (bu[:, :, None] * bv[:, None, :]).reshape(len(bu), nu * nv)


def evaluate(controls: np.ndarray, u: np.ndarray, v: np.ndarray, nu: int, nv: int,
             du: int = 0, dv: int = 0) -> np.ndarray:
    """(L, 3) surface points (or partial derivatives) of (nu * nv, 3) ``controls`` at (u, v)."""
    return surface(u, v, nu, nv, du, dv) @ controls
