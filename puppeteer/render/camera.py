"""A perspective look-at camera that orbits a subject, with presets that frame any head mesh.

The camera sits on a sphere around ``target``: ``azimuth`` 0 is straight in front of the face
(on +z, looking along -z), positive azimuth moves it towards the subject's left (+x), positive
``elevation`` above. Presets: "front" (0 degrees), "three-quarter" (37.5 degrees to the subject's
left, so the left cheek turns towards the viewer) and "side" (90 degrees, the left profile).
Both angled views go to the same side so a series of renders reads as one turn of the head.

``preset`` aims at the centre of the mesh's bounding box and ``framed`` computes the distance at
which every vertex fits the image with a margin, so the presets frame whatever mesh they are
given rather than a hard-coded head size. The live
app moves the camera with ``orbit`` and ``zoom``; the projection's near and far planes follow
the distance so depth precision stays good at any zoom.

Matrices are float64 4x4 in the usual row-major maths convention (``P @ V @ p``); ``gl()``
gives the float32 column-major bytes that GL uniforms expect.
"""

from __future__ import annotations

from typing import Self

import math
from dataclasses import dataclass, field, replace

import numpy as np

from puppeteer.errors import unknown_name

VIEWS: dict[str, float] = {"front": 0.0, "three-quarter": 37.5, "side": 90.0}
MAX_ELEVATION = 85.0


def gl(matrix: np.ndarray) -> bytes:
    """A row-major float matrix as the column-major float32 bytes GL uniforms take."""
    return np.ascontiguousarray(np.asarray(matrix, dtype=np.float32).T).tobytes()


def look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """(4, 4) view matrix of a camera at ``eye`` looking at ``target``."""
    f = target - eye
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fov_y: float, aspect: float, near: float, far: float) -> np.ndarray:
    """(4, 4) GL projection matrix; ``fov_y`` in degrees."""
    t = 1.0 / math.tan(math.radians(fov_y) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = t / aspect
    m[1, 1] = t
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def bounds_of(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(min, max) corners of the axis-aligned box around (N, 3) points."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return points.min(axis=0), points.max(axis=0)


def box_corners(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """(8, 3) corners of the box between ``lo`` and ``hi``."""
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])


@dataclass
class Camera:
    """An orbiting perspective camera; angles in degrees, lengths in cm.

    Attributes:
        target: (3,) point looked at (the subject's centre).
        distance: from the target to the camera.
        azimuth: about +y from the front, positive towards the subject's left (+x).
        elevation: above the horizontal plane through the target.
        fov_y: vertical field of view.
        aspect: width / height of the image.
        radius: size of the subject (bounding sphere), sets near/far planes and zoom limits.
    """

    target: np.ndarray = field(default_factory=lambda: np.zeros(3))
    distance: float = 80.0
    azimuth: float = 0.0
    elevation: float = 0.0
    fov_y: float = 20.0
    aspect: float = 1.0
    radius: float = 15.0

    # -- construction ---------------------------------------------------------------------------

    @classmethod
    def preset(cls, view: str, points: np.ndarray, aspect: float = 1.0, fov_y: float = 20.0,
               margin: float = 1.12, elevation: float = 0.0) -> Self:
        """The named view (see VIEWS) of the points (e.g. mesh vertices), framed with a margin.

        The camera looks at the centre of the points' bounding box and stands back just far
        enough for every point to fit, so each view is as tight as its silhouette allows.
        """
        if view not in VIEWS:
            raise unknown_name("view", view, VIEWS)
        lo, hi = bounds_of(points)
        cam = cls(target=(lo + hi) / 2.0, azimuth=VIEWS[view], elevation=elevation,
                  fov_y=fov_y, aspect=aspect, radius=float(np.linalg.norm(hi - lo) / 2.0))
        return cam.framed(points, margin)

    def framed(self, points: np.ndarray, margin: float = 1.12) -> Self:
        """A copy at the distance where all points fit the image, ``margin`` >= 1 to spare.

        For a point r (relative to the target) with camera axes right u, up v and the direction
        b from target to camera, its depth is d - r.b and it is inside the frustum when
        |r.u| <= (d - r.b) tan(fov_x/2) / margin (likewise for v): the smallest d meeting that
        for every point is exact, whatever the view direction. Pass a box's corners to frame
        the box.
        """
        tan_v = math.tan(math.radians(self.fov_y) / 2.0)
        tan_h = tan_v * self.aspect
        right, up, back = self.axes()
        r = np.asarray(points, dtype=np.float64).reshape(-1, 3) - self.target
        need_h = r @ back + np.abs(r @ right) * margin / tan_h
        need_v = r @ back + np.abs(r @ up) * margin / tan_v
        distance = float(max(need_h.max(), need_v.max()))
        return replace(self, distance=max(distance, self.radius * 1.05))

    # -- movement for the live app --------------------------------------------------------------

    def orbit(self, d_azimuth: float, d_elevation: float = 0.0) -> None:
        """Turn around the target; elevation stays within +-85 degrees (never over the pole)."""
        self.azimuth = (self.azimuth + d_azimuth + 180.0) % 360.0 - 180.0
        self.elevation = float(np.clip(self.elevation + d_elevation, -MAX_ELEVATION, MAX_ELEVATION))

    def zoom(self, factor: float) -> None:
        """Move closer (factor > 1) or away (< 1), kept between 1.2 and 20 subject radii."""
        if not factor > 0:
            return
        self.distance = float(np.clip(self.distance / factor, 1.2 * self.radius, 20.0 * self.radius))

    # -- derived quantities ---------------------------------------------------------------------

    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Unit right, up and back (target -> camera) vectors of the camera in world space."""
        az, el = math.radians(self.azimuth), math.radians(self.elevation)
        back = np.array([math.sin(az) * math.cos(el), math.sin(el), math.cos(az) * math.cos(el)])
        right = np.array([math.cos(az), 0.0, -math.sin(az)])
        up = np.cross(back, right)
        return right, up, back

    @property
    def position(self) -> np.ndarray:
        return self.target + self.distance * self.axes()[2]

    def view_matrix(self) -> np.ndarray:
        _, up, _ = self.axes()
        return look_at(self.position, self.target, up)

    def near_far(self) -> tuple[float, float]:
        near = max(self.distance - 2.0 * self.radius, self.distance * 0.05, 0.1)
        return near, self.distance + 2.0 * self.radius

    def projection_matrix(self) -> np.ndarray:
        near, far = self.near_far()
        return perspective(self.fov_y, self.aspect, near, far)

    def view_projection(self) -> np.ndarray:
        return self.projection_matrix() @ self.view_matrix()

    def to_view(self, direction: np.ndarray | tuple[float, float, float]) -> np.ndarray:
        """A direction given in camera space (x right, y up, z towards the viewer) in world space."""
        right, up, back = self.axes()
        d = np.asarray(direction, float)
        w = d[0] * right + d[1] * up + d[2] * back
        return w / np.linalg.norm(w)

    def project(self, points: np.ndarray, size: tuple[int, int]) -> np.ndarray:
        """(N, 3) world points -> (N, 3) pixel x, y (origin bottom-left) and clip w."""
        p = np.c_[np.asarray(points, float).reshape(-1, 3), np.ones(len(np.asarray(points).reshape(-1, 3)))]
        clip = p @ self.view_projection().T
        w = clip[:, 3:4]
        ndc = clip[:, :2] / np.where(np.abs(w) < 1e-12, 1e-12, w)
        xy = (ndc * 0.5 + 0.5) * np.asarray(size, float)
        return np.c_[xy, w]
