"""The eyes follow the mouse cursor (toggle with G): a state source writing ``gaze_x``/``gaze_y``.

The cursor is read as a point the face should look at: on the ray from the camera through the
cursor, halfway between the viewer and the face, so the eyes turn towards where the cursor is
seen and converge a little, like someone looking at a person pointing. The direction from the
midpoint between the eyes to that point becomes yaw and pitch, and those, divided by the eye's
range (``configs/face/eyes.toml``), become the gaze controls in [-1, 1]. Writing controls (not
a pose) keeps the gaze in the face state, so a take records it like any fader.
"""

from __future__ import annotations

import math

import numpy as np

from puppeteer.face.controls import FaceState
from puppeteer.render.camera import Camera


def cursor_ray(camera, cursor: tuple[float, float], size: tuple[int, int]) -> np.ndarray:
    """Unit world direction from the camera through window point ``cursor`` (origin top-left)."""
    width, height = size
    ndc_x = 2.0 * cursor[0] / max(1, width) - 1.0
    ndc_y = 1.0 - 2.0 * cursor[1] / max(1, height)
    tan_v = math.tan(math.radians(camera.fov_y) / 2.0)
    right, up, back = camera.axes()
    d = ndc_x * tan_v * camera.aspect * right + ndc_y * tan_v * up - back
    return d / np.linalg.norm(d)


def gaze_controls(eyes, camera, cursor: tuple[float, float], size: tuple[int, int]) -> tuple[float, float]:
    """(gaze_x, gaze_y) in [-1, 1] that aim the eyes at the cursor."""
    centre = (eyes.eyes["right"].centre + eyes.eyes["left"].centre) / 2.0
    point = camera.position + cursor_ray(camera, cursor, size) * (camera.distance * 0.5)
    d = point - centre
    yaw = math.degrees(math.atan2(d[0], d[2]))
    pitch = math.degrees(math.atan2(d[1], math.hypot(d[0], d[2])))
    r = eyes.eyes["left"].range
    gx = yaw / r.yaw
    gy = pitch / r.pitch_axis(pitch)
    return float(np.clip(gx, -1.0, 1.0)), float(np.clip(gy, -1.0, 1.0))


class CursorGaze:
    """StateSource: while ``enabled`` and the cursor is in the window, gaze follows it."""

    def __init__(self, eyes, enabled: bool = False) -> None:
        self.eyes = eyes
        self.enabled = enabled and eyes is not None
        self.cursor: tuple[float, float] | None = None
        self.camera: Camera | None = None
        self.size: tuple[int, int] = (1, 1)

    def toggle(self) -> bool:
        self.enabled = not self.enabled and self.eyes is not None
        return self.enabled

    def move(self, x: float, y: float) -> None:
        self.cursor = (x, y)

    def apply(self, time: float, state: FaceState) -> None:
        if not self.enabled or self.cursor is None or self.camera is None:
            return
        if "gaze_x" not in state.space.index:
            return
        gx, gy = gaze_controls(self.eyes, self.camera, self.cursor, self.size)
        state.set("gaze_x", gx)
        state.set("gaze_y", gy)

    def close(self) -> None:
        pass
