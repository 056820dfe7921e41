"""The jaw (paper 3.4): a rotation about an axis parallel to x through the jaw pivot.

Every point turns about the axis by its own share f of the jaw angle, a smooth field over the
face so that nothing tears:

- on the lips, by their place round the mouth (nu): the middle of the lower lip turns fully
  (f = 1), the corners by a third (``corner_share`` s), the upper lip is pulled down by its
  corners only, with nothing in its middle. One smooth formula does all of that:
      f_lip(nu) = s + (1/2 - s) sin(nu)^2 - sin(nu)^3 / 2
  (1 at nu = 3 pi / 2, s at the corners nu = 0, pi, 0 at nu = pi / 2). It is a polynomial in
  sin(nu), so smooth round the mouth and the lips stay C2 however far the jaw opens; and the
  upper and lower lip part only as the cube of the angle from a corner (sin^3 is the only odd
  term), so the corners of the open mouth stay pointed, as a mouth's do, rather than opening
  at once into a slot with straight sides (what a term in sin(nu) does near the corners,
  where nu grows as the square root of the distance from the corner);
- on the rest of the face, the lower face turns with the jaw: fully below the line from the
  mouth corners back towards the ear, nothing above it, with a smooth fall-off of
  ``cheek_band`` across it; below the jaw's lower border the neck takes over within
  ``neck_band``; behind the jaw's branch nothing moves;
- between the two, the lip rule hands over to the face's within ``lip_reach`` of the lips (in
  the lip surface's v).

The rotation is applied in increments at the points' current positions (rotations about one
axis add up), so the jaw combines with the muscles in the same parallel loop. Beyond the paper,
the jaw also slides forwards by ``glide`` as it opens, each point by its share: a mandible does
(its condyles glide down their eminences), and without it a wide-open chin swings back into
the throat. The lower teeth and the tongue follow ``transform``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puppeteer.face.lips import smoothstep
from puppeteer.face.mouth_config import JawParams
from puppeteer.face.mouth_frame import MouthFrame

#: how far back of the pivot (cm) the jaw's influence ends, and over how much it fades
BEHIND, BEHIND_FADE = 1.0, 4.0
#: the corner -> ear line rises this much per cm outwards
LINE_SLOPE = 0.55
#: the jaw's lower border: (z, y) at the chin and at the angle of the jaw, relative to the chin
#: landmark; the border rises between them
BORDER_CHIN, BORDER_ANGLE = (0.0, -0.7), (-6.5, 2.5)
#: motion-bound slack (cm) for the radius growing as other stages move a point
RADIUS_SLACK = 3.0


def lip_share(nu: np.ndarray, corner: float) -> np.ndarray:
    """f_lip(nu): the share of the jaw angle a point of the lips turns by (see the module)."""
    s = np.sin(nu)
    return corner + (0.5 - corner) * s * s - 0.5 * s ** 3


def rotation_x(angle: float | np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotations about +x by ``angle`` (positive opens: the chin goes down and back)."""
    angle = np.asarray(angle, dtype=np.float64)
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(angle.shape + (3, 3))
    out[..., 0, 0] = 1.0
    out[..., 1, 1], out[..., 1, 2] = c, -s
    out[..., 2, 1], out[..., 2, 2] = s, c
    return out


@dataclass(frozen=True)
class Jaw:
    """The jaw's pivot, its largest angle and its share field over the face."""

    pivot: np.ndarray          # (3,) a point of the axis (parallel to x)
    max_angle: float           # radians, jaw_open = 1
    frame: MouthFrame
    chin: np.ndarray           # (3,) the chin landmark
    params: JawParams

    @classmethod
    def from_mesh(cls, landmarks: dict[str, np.ndarray], frame: MouthFrame, params: JawParams) -> "Jaw":
        pivot = 0.5 * (np.asarray(landmarks["jaw_pivot_right"], dtype=np.float64)
                       + np.asarray(landmarks["jaw_pivot_left"], dtype=np.float64))
        return cls(pivot, params.max_angle, frame, np.asarray(landmarks["chin"], dtype=np.float64), params)

    def face_share(self, points: np.ndarray) -> np.ndarray:
        """(P,) the share of the jaw angle away from the lips: the lower face, faded."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        fr, band = self.frame, self.params.cheek_band
        out = np.abs(p[:, 0] - fr.centre[0]) - fr.half_width
        soft = 0.5 * (out + np.sqrt(out * out + 0.25))              # a rounded max(out, 0)
        line = np.maximum(fr.seam_y(p[:, 0]), fr.centre[1]) + LINE_SLOPE * soft
        below = smoothstep((line - p[:, 1] + band) / (2.0 * band))
        (z0, y0), (z1, y1) = BORDER_CHIN, BORDER_ANGLE
        t = np.clip((p[:, 2] - (self.chin[2] + z0)) / (z1 - z0), 0.0, 1.0)
        border = self.chin[1] + y0 + t * (y1 - y0)
        neck = smoothstep((p[:, 1] - border + self.params.neck_band) / self.params.neck_band)
        front = smoothstep((p[:, 2] - (self.pivot[2] + BEHIND)) / BEHIND_FADE)
        return below * neck * front

    def share(self, points: np.ndarray, nu: np.ndarray, v: np.ndarray) -> np.ndarray:
        """(P,) f of points at rest with their place round the mouth (nu) and lip-surface v."""
        reach = self.params.lip_reach
        lips = 1.0 - smoothstep((np.asarray(v) - 1.0) / (reach - 1.0))
        return lips * lip_share(nu, self.params.corner_share) + (1.0 - lips) * self.face_share(points)

    def turn(self, points: np.ndarray, angles: np.ndarray) -> np.ndarray:
        """(P, 3) displacement of (P, 3) points turned by (P,) angles about the axis."""
        c, s = np.cos(angles), np.sin(angles)
        y = points[:, 1] - self.pivot[1]
        z = points[:, 2] - self.pivot[2]
        out = np.zeros_like(points)
        out[:, 1] = y * (c - 1.0) - z * s
        out[:, 2] = y * s + z * (c - 1.0)
        return out

    def radius(self, points: np.ndarray) -> np.ndarray:
        """(P,) distance of points from the axis."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        return np.hypot(p[:, 1] - self.pivot[1], p[:, 2] - self.pivot[2])

    def transform(self, level: float) -> np.ndarray:
        """(4, 4) the rigid motion of the lower jaw (lower teeth, tongue) at ``jaw_open`` = level:
        the turn about the axis, then the glide forwards."""
        m = np.eye(4)
        m[:3, :3] = rotation_x(level * self.max_angle)
        m[:3, 3] = self.pivot - m[:3, :3] @ self.pivot + np.array([0.0, 0.0, level * self.params.glide])
        return m
