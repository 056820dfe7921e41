"""Waters' sphincter muscle for Orbicularis Oculi pars orbitalis: the skin around the eye squeezed.

Waters (1987) models a sphincter as an elliptical zone about a centre whose skin moves towards
the centre with a fall-off over the zone's radius. Three choices adapt it to the eye:

- Where it pulls: the orbital part is fixed at the medial orbital margin and draws the brow,
  temple and cheek towards the inner corner of the eye, so the centre sits towards the nose of
  the eye centre, and the zone is an egg: half-axis ``lateral`` towards the temple, ``medial``
  towards the nose (short, so the zone ends before the midline), ``vertical`` up and down. With
  (dx, dy) from the centre and l = lateral or medial by the side dx is on, the zone's radius is
  r = sqrt((dx / l)^2 + (dy / vertical)^2).
- The fall-off: Waters' mouth sphincter is strongest at its centre, where the lips are; here the
  centre is the palpebral fissure and the muscle a ring over the orbital rim, so the fall-off is
  a bump on the ring, f(r) = (4 u (1 - u))^2 with u = (r - r0) / (1 - r0) for r0 <= r <= 1
  (``inner`` = r0), else 0: zero with zero slope at both ends, 1 half way.
- The motion: for a contraction increment c, (dx', dy') = -c k f(r) (dx, dy) / (r L),
  L = sqrt(mean(lateral, medial) vertical), i.e. towards the centre by k l / L along a half-axis
  of length l, and forwards by c bulge f(r) max(0, -dy / (vertical r)) below the centre only (ours:
  the squeezed cheek bunches up under the lower lid, the cheek raise of AU6; a forward ring all
  round reads as swelling). The skin is compressed by at most about 3 k / (L (1 - r0)), under a
  half at full squeeze, so it never folds.

On the lids the sphincter must not part what the lid model closes. A lid vertex with fall-off
weight w (1 on the margin) takes (1 - w) of the motion above plus ``lid_share`` * w of the
*horizontal* motion the sphincter gives at its x on the zone's horizontal axis (dy = 0): the two
margins of a column share x, so they move alike and a closed eye stays closed, while the fissure
still shortens from the temple side (the lateral canthus is drawn in a few millimetres) and the
lid skin hands over smoothly to the surrounding skin at the edge of the lid regions. Since
nothing else moves a lid vertex, this share is taken at the rest positions (a fixed field times
the squeeze, see ``kernels.LidPose``).

The zone is evaluated at the current positions, step by step, like the vector muscles, so it
combines with them in the paper's parallel scheme. Which vertices it may move (the cut-off): the
eye's own side of the eyelid, middle-face and upper-face regions, within the zone grown by
``reach`` at rest (for skin that other muscles carry into it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from puppeteer.face.eyelids.config import LidConfig
from puppeteer.face.eyelids.geometry import SIDE_SIGN
from puppeteer.face.mesh import REGION_NUMBER, FaceMesh

REGIONS = ("lower_eyelid", "upper_eyelid", "middle_face", "upper_face")


def bump(u: np.ndarray) -> np.ndarray:
    """(4 u (1 - u))^2 on [0, 1], 0 outside."""
    u = np.clip(u, 0.0, 1.0)
    return (4.0 * u * (1.0 - u)) ** 2


@dataclass(frozen=True)
class Zone:
    """One eye's sphincter: centre (x, y), half-axes, side, inner radius, gains, its vertices."""

    centre: np.ndarray
    lateral: float
    medial: float
    vertical: float
    side: float       # x of the temple side relative to the centre: -1 right eye, +1 left
    inner: float
    gain: float       # k / L
    bulge: float
    vertices: np.ndarray
    lid_share: float = 1.0

    @property
    def longest(self) -> float:
        return max(self.lateral, self.medial, self.vertical)

    def radius(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The zone's radius of points (x, y): 1 on its edge."""
        dx = np.asarray(x) - self.centre[0]
        half = np.where(dx * self.side > 0, self.lateral, self.medial)
        return np.hypot(dx / half, (np.asarray(y) - self.centre[1]) / self.vertical)

    def falloff(self, r: np.ndarray) -> np.ndarray:
        return bump((np.asarray(r) - self.inner) / (1.0 - self.inner))

    def displacement(self, points: np.ndarray, amount: float, lid_weight: np.ndarray | None = None) -> np.ndarray:
        """(n, 3) motion of (n, 3) points for a contraction increment (the reference form)."""
        w = np.zeros(len(points)) if lid_weight is None else np.asarray(lid_weight)
        dx, dy = points[:, 0] - self.centre[0], points[:, 1] - self.centre[1]
        r = np.maximum(self.radius(points[:, 0], points[:, 1]), 1e-12)
        f = self.falloff(r) * amount
        g = self.gain * f / r
        out = np.stack([-g * dx, -g * dy, self.bulge * f * np.maximum(-dy / (self.vertical * r), 0.0)], axis=1)
        out *= (1.0 - w)[:, None]
        r_axis = np.maximum(self.radius(points[:, 0], np.full(len(points), self.centre[1])), 1e-12)
        out[:, 0] -= self.lid_share * w * self.gain * self.falloff(r_axis) * amount * dx / r_axis
        return out


def zone(mesh: FaceMesh, side: str, cfg: LidConfig) -> Zone:
    """The ``side`` eye's sphincter zone on ``mesh`` (eye centre from its landmarks)."""
    eye = np.asarray(mesh.landmarks[f"eye_{side}_center"], dtype=np.float64)
    ox, oy = cfg.sphincter_centre
    sign = SIDE_SIGN[side]
    centre = np.array([eye[0] + sign * ox, eye[1] + oy])
    lateral, medial, vertical = cfg.sphincter_axes
    flagged = np.isin(mesh.region, [REGION_NUMBER[f"{side}_{r}"] for r in REGIONS])
    v = mesh.vertices
    dx = v[:, 0] - centre[0]
    half = np.where(dx * sign > 0, lateral, medial)
    reach = np.hypot(dx / (half + cfg.sphincter_reach), (v[:, 1] - centre[1]) / (vertical + cfg.sphincter_reach))
    front = v[:, 2] > eye[2] - 2.0 * max(lateral, vertical)
    scale = math.sqrt(0.5 * (lateral + medial) * vertical)
    return Zone(centre, lateral, medial, vertical, sign, cfg.sphincter_inner, cfg.sphincter_k / scale,
                cfg.sphincter_bulge, np.flatnonzero(flagged & (reach < 1.0) & front), cfg.sphincter_lid_share)
