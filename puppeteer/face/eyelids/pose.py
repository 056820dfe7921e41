"""The lid pose as a function of the (coupled) levels: how far each margin turns about the hinge.

Parke's method mixes a spherical mapping (the lid turns about the eyeball centre) with linear
interpolation. Here the interpolation is in hinge coordinates: per column s of the opening, with
shape(s) = g(s) / g_max (g the rest opening, 1 at its widest, 0 at the canthi), the *open* pose
of the margins is the rest pose plus what the levator, the gaze and the squeeze do,

    upper:  phi_U = phi_u0 + shape * alpha,  alpha = levator * raise + follow_u * pitch - squeeze * s_u
    lower:  phi_L = phi_l0 + shape * beta,   beta  = follow_l * pitch + squeeze * s_l

and closing c interpolates both linearly to the meeting line, a ``lower_share`` of the way up
the open opening O = phi_U - phi_L = shape * (g_max + alpha - beta):

    phi_M = phi_L + lower_share * O,   phi_u = phi_U + c (phi_M - phi_U),   phi_l = phi_L + c (phi_M - phi_L)

and likewise rho to the meeting rho (lower_share of the way from the lower margin's). At c = 1
both margins are at (s, rho_M, phi_M): closed, with no gap and no overlap, whatever the gaze,
levator or squeeze; at c < 1 the gap (1 - c) O is never negative (alpha is kept >= beta - g_max).
Because every term is ``shape(s)`` times a number per eye, a margin's turn is one coefficient
per lid times a per-vertex constant; the lid skin turns by its fall-off weight times the turn
of the margin in its column. This module computes those coefficients (two per eye, upper and
lower, in radians per unit of shape) and the closing per eye that scales the rho change.
"""

from __future__ import annotations

import numpy as np

from puppeteer.face.eyelids.config import LidConfig


def follow(cfg: LidConfig, pitch: float) -> tuple[float, float]:
    """(upper, lower) fractions of the eye's pitch the margins follow, for this pitch's sign."""
    if pitch >= 0.0:
        return cfg.follow_upper_up, cfg.follow_lower_up
    return cfg.follow_upper_down, cfg.follow_lower_down


def lid_turns(cfg: LidConfig, widest: float, close: float, levator: float, squeeze: float,
              pitch: float) -> tuple[float, float]:
    """(upper, lower) margin turns at shape 1, radians, for one eye (pitch in radians, + up)."""
    fu, fl = follow(cfg, pitch)
    alpha = levator * cfg.levator_raise + fu * pitch - squeeze * cfg.squeeze_upper
    beta = fl * pitch + squeeze * cfg.squeeze_lower
    alpha = max(alpha, beta - widest)
    opening = widest + alpha - beta
    share = cfg.lower_share
    return alpha - close * (1.0 - share) * opening, beta + close * share * opening


def coefficients(cfg: LidConfig, widest: tuple[float, float], close, levator, squeeze,
                 pitch) -> np.ndarray:
    """(4,) turns [right upper, right lower, left upper, left lower] from per-eye (2,) levels."""
    out = np.empty(4)
    for e in (0, 1):
        out[2 * e:2 * e + 2] = lid_turns(cfg, widest[e], close[e], levator[e], squeeze[e], pitch[e])
    return out
