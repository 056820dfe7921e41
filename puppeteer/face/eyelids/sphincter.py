"""Waters' sphincter muscle for Orbicularis Oculi pars orbitalis: the skin around the eye squeezed.

Waters (1987) models a sphincter as an elliptical zone about a centre, half-axes (lx, ly) in the
face plane, whose skin moves towards the centre with a fall-off over the elliptical radius
r = sqrt((dx / lx)^2 + (dy / ly)^2) of a point at (dx, dy) from the centre. For the mouth his
fall-off is largest at the centre (f = 1 - r), where the lips are. Around the eye the centre is
the palpebral fissure, whose lids the lid model moves (and must keep closed), and the orbital
part of the muscle is a ring over the orbital rim; so we move the fall-off's peak onto that ring:

    f(r) = (4 u (1 - u))^2,  u = (r - r0) / (1 - r0),   for r0 <= r <= 1, else 0

(a smooth bump: zero with zero slope at ``inner`` = r0 and at the edge, 1 half way between;
the polynomial rather than sin^2 because it is cheaper and the same shape to within a few per
cent), and a contraction increment c moves a point by

    (dx', dy') = -c k f(r) (dx, dy) / (r sqrt(lx ly)),    dz' = c bulge f(r) max(0, -dy / (r ly))

towards the centre (k cm along the half-axis sqrt(lx ly), a little more along the longer one)
and, below the eye, forwards: the ``bulge`` is ours, the squeezed cheek bunches up under the
lower lid (the cheek raise of AU6), which an in-plane motion alone would not show; it is
largest straight below the centre and nothing level with it or above (a forward ring all round
the eye reads as swelling, not squeezing). The inner edge is wide enough that the skin is
compressed by at most about 3 k / ((1 - r0) ly) (under a half at full squeeze), so it never
folds. The zone is
evaluated at the current positions, step by step, like the vector muscles, so it combines with
them in the paper's parallel scheme.

Which vertices it may move (the cut-off): the eye's own side of the eyelid, middle-face and
upper-face regions, within the zone grown by ``reach`` at rest. On the lid regions the motion is
scaled by (1 - lid fall-off weight), so the lid margins are moved by the lid model alone (which
keeps a closed eye closed) and the lid skin hands over smoothly to the sphincter at the edge of
the lid regions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from puppeteer.face.eyelids.config import LidConfig
from puppeteer.face.eyelids.geometry import SIDE_SIGN
from puppeteer.face.mesh import REGION_NUMBER, FaceMesh

REGIONS = ("lower_eyelid", "upper_eyelid", "middle_face", "upper_face")


@dataclass(frozen=True)
class Zone:
    """One eye's sphincter: centre (x, y), half-axes, inner radius, gains, its vertices."""

    centre: np.ndarray
    axes: tuple[float, float]
    inner: float
    gain: float       # k / sqrt(lx ly)
    bulge: float
    vertices: np.ndarray

    def radius(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Elliptical radius of points (x, y): 1 on the zone's edge."""
        return np.hypot((x - self.centre[0]) / self.axes[0], (y - self.centre[1]) / self.axes[1])

    def falloff(self, r: np.ndarray) -> np.ndarray:
        """f(r): 0 inside ``inner`` and outside the zone, 1 half way between."""
        u = np.clip((r - self.inner) / (1.0 - self.inner), 0.0, 1.0)
        return (4.0 * u * (1.0 - u)) ** 2

    def displacement(self, points: np.ndarray, amount: float) -> np.ndarray:
        """(n, 3) displacement of (n, 3) points for a contraction increment ``amount`` (reference form)."""
        dx, dy = points[:, 0] - self.centre[0], points[:, 1] - self.centre[1]
        r = self.radius(points[:, 0], points[:, 1])
        f = self.falloff(r) * amount
        g = self.gain * f / np.maximum(r, 1e-12)
        below = np.maximum(-dy / self.axes[1] / np.maximum(r, 1e-12), 0.0)
        return np.stack([-g * dx, -g * dy, self.bulge * f * below], axis=1)


def zone(mesh: FaceMesh, side: str, cfg: LidConfig) -> Zone:
    """The ``side`` eye's sphincter zone on ``mesh`` (eye centre from its landmarks)."""
    eye = np.asarray(mesh.landmarks[f"eye_{side}_center"], dtype=np.float64)
    ox, oy = cfg.sphincter_centre
    centre = np.array([eye[0] + SIDE_SIGN[side] * ox, eye[1] + oy])
    lx, ly = cfg.sphincter_axes
    flagged = np.isin(mesh.region, [REGION_NUMBER[f"{side}_{r}"] for r in REGIONS])
    v = mesh.vertices
    reach = np.hypot((v[:, 0] - centre[0]) / (lx + cfg.sphincter_reach),
                     (v[:, 1] - centre[1]) / (ly + cfg.sphincter_reach))
    front = v[:, 2] > eye[2] - 2.0 * max(lx, ly)
    return Zone(centre, (lx, ly), cfg.sphincter_inner, cfg.sphincter_k / math.sqrt(lx * ly),
                cfg.sphincter_bulge, np.flatnonzero(flagged & (reach < 1.0) & front))
