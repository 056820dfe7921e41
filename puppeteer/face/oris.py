"""Orbicularis Oris (paper 3.2): the pucker, as a displacement of the lip surface's control points.

The paper's rule for control point i at contraction o is p'_i = p_i + o (theta_i + e(p_i) + x_i)
(after Guiard-Marigny et al. 1996). We read its three terms as displacements computed once, at
rest, so the motion is linear in o and the same whatever the path (the parallel loop adds it in
steps of dc):

- e(p_i), towards the ellipse the contracted mouth forms: the mouth narrows towards its middle
  (x' scaled by ``narrow``), the lips bunch up and grow taller (y' scaled by ``thicken``), their
  inner edges part into the small round opening of the pucker (half-axes ``opening``: the seam
  opens where the narrowed mouth lies inside that ellipse and stays closed at the sides), and a
  point moving inwards comes forwards onto the dental arch (the parabola from the corners to
  the middle of the seam), as lips pushed together along the teeth do;
- x_i, the forward extrusion: ``protrude`` in the middle of the lips, two thirds of it at the
  corners;
- theta_i, the rotation of puckering: each lip turns outwards about the seam, where the lips
  meet (the red of the upper lip tips forwards and up, the lower lip's forwards and down, while
  the lips stay together), by ``evert`` in the middle of the lips and not at the corners
  (angle ~ sin nu).

All three fade from the lips into the skin over ``skin_fade`` (in the lip surface's v), and the
same displacement field is given to the skin vertices round the lips, not only to the control
points: a pucker that moved the lips by a centimetre and left the skin beside them in place
would fold the face at the surface's edge (the paper's lips are a separate surface; ours are
part of the face).
"""

from __future__ import annotations

import numpy as np

from puppeteer.face.lips import LipCoordinates, smoothstep
from puppeteer.face.mouth_config import OrisParams


def pucker(points: np.ndarray, nu: np.ndarray, v: np.ndarray, coords: LipCoordinates,
           params: OrisParams) -> np.ndarray:
    """(P, 3) displacement at full contraction of points at rest, given their nu and v."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    frame = coords.frame
    fade = 1.0 - smoothstep((v - params.skin_fade[0]) / (params.skin_fade[1] - params.skin_fade[0]))
    lips = 1.0 - smoothstep((v - coords.lip_v) / 0.5)
    side = np.sign(np.sin(nu))
    # e: towards the contracted mouth's ellipse
    xp = p[:, 0] - frame.centre[0]
    yp = p[:, 1] - frame.seam_y(p[:, 0])
    xt = xp * params.narrow
    ox, oy = params.opening
    parting = oy * np.sqrt(np.clip(1.0 - (xt / ox) ** 2, 0.0, None))
    yt = yp * (1.0 + (params.thicken - 1.0) * lips) + side * parting
    e = np.zeros_like(p)
    e[:, 0] = xt - xp
    e[:, 1] = frame.seam_y(frame.centre[0] + xt) + yt - p[:, 1]
    e[:, 2] = frame.arch_z(frame.centre[0] + xt) - frame.arch_z(p[:, 0])
    # x: forwards
    x = np.zeros_like(p)
    x[:, 2] = params.protrude * (2.0 + np.sin(nu) ** 2) / 3.0
    # theta: each lip turns outwards about the seam, where the lips meet
    hinge_y = frame.seam_y(p[:, 0])
    hinge_z = frame.arch_z(p[:, 0])
    angle = params.evert * np.sin(nu) * lips
    c, s = np.cos(angle), np.sin(angle)
    dy, dz = p[:, 1] - hinge_y, p[:, 2] - hinge_z
    theta = np.zeros_like(p)
    theta[:, 1] = dy * (c - 1.0) - dz * s
    theta[:, 2] = dy * s + dz * (c - 1.0)
    return fade[:, None] * (theta + e + x)
