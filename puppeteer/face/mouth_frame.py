"""Where a point is relative to the mouth: elliptic coordinates about the lip seam.

The closed mouth is a slit from corner to corner. Elliptic coordinates with their foci at the two
corners describe exactly that: mu = 0 is the slit itself, a curve mu = const is an ellipse round
the mouth (the lips' rings), and nu runs once round it. That makes them the natural (u, v) of a
lip surface shaped like a ring (periodic in u) with the seam as its inner edge, and of the rules
that are stated per place on the lips (the jaw's one-third corners, the pucker's ellipse):

    x' = x - centre_x,   y' = y - seam(x)    (seam: the parabola through the corners and the
                                               middle of the seam, so the slit is straight)
    x' = -a cosh(mu) cos(nu),   y' = a sinh(mu) sin(nu)

with a the half-width between the corners. nu = 0 is the subject's right corner (-x), pi/2 the
middle of the upper lip, pi the left corner, 3 pi/2 the middle of the lower lip; u = nu / 2 pi.
The frame is built from landmarks (mouth corners, inner lip points), so any mesh that names them
gets the same coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TAU = 2.0 * np.pi


@dataclass(frozen=True)
class MouthFrame:
    """The mouth's centre, half-width and seam curve, from landmarks.

    Attributes:
        centre: (3,) midpoint between the corners (cm).
        half_width: a, half the distance between the corners.
        seam_mid_y: y of the seam in the middle; the corners lie ``droop`` below it.
        droop: how far the corners sit below the middle of the seam.
        corner_z: z of the corners, middle_z: z of the seam in the middle (the dental arch).
    """

    centre: np.ndarray
    half_width: float
    seam_mid_y: float
    droop: float
    corner_z: float
    middle_z: float

    @classmethod
    def from_landmarks(cls, landmarks: dict[str, np.ndarray]) -> "MouthFrame":
        right = np.asarray(landmarks["mouth_corner_right"], dtype=np.float64)
        left = np.asarray(landmarks["mouth_corner_left"], dtype=np.float64)
        middle = 0.5 * (np.asarray(landmarks["upper_lip_inner"], dtype=np.float64)
                        + np.asarray(landmarks["lower_lip_inner"], dtype=np.float64))
        centre = 0.5 * (right + left)
        return cls(centre=centre, half_width=float(0.5 * (left[0] - right[0])),
                   seam_mid_y=float(middle[1]), droop=float(middle[1] - centre[1]),
                   corner_z=float(centre[2]), middle_z=float(middle[2]))

    def seam_y(self, x: np.ndarray) -> np.ndarray:
        s = (np.asarray(x, dtype=np.float64) - self.centre[0]) / self.half_width
        return self.seam_mid_y - self.droop * s * s

    def elliptic(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(mu, nu) of (L, 3) points: mu >= 0 from the slit, nu in [0, 2 pi) round the mouth."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        xp = p[:, 0] - self.centre[0]
        yp = p[:, 1] - self.seam_y(p[:, 0])
        w = np.arccosh((-xp + 1j * yp) / self.half_width)
        mu = np.abs(w.real)
        angle = np.abs(w.imag)
        nu = np.where(yp >= 0.0, angle, TAU - angle)
        return mu, nu % TAU

    def arch_z(self, x: np.ndarray) -> np.ndarray:
        """z of the seam's parabola in depth: the middle of the seam to the corners (the arch)."""
        s = (np.asarray(x, dtype=np.float64) - self.centre[0]) / self.half_width
        return self.middle_z - (self.middle_z - self.corner_z) * s * s
