"""The frame loop's camera: the renderer's orbit camera with its matrices computed once per pose.

A frame asks the camera for its view-projection matrix about seven times (the skin, the eyes,
the openings, the face's screen rectangle) and for its axes some twenty; each view-projection
costs about 0.16 ms of numpy, over a millisecond a frame for a camera that moves only when the
mouse drags it. ``LiveCamera`` keeps the last pose's results and recomputes them only when a
field changed (orbit, zoom, resize, reset), so the rest of the renderer is untouched.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puppeteer.render.camera import Camera
from puppeteer.render.offscreen import portrait_points


@dataclass
class LiveCamera(Camera):
    def _key(self) -> tuple:
        t = self.target
        return (float(t[0]), float(t[1]), float(t[2]), self.distance, self.azimuth, self.elevation,
                self.fov_y, self.aspect, self.radius)

    def _cached(self, name: str, compute):
        key = self._key()
        cache = self.__dict__.setdefault("_memo", {})
        if cache.get("key") != key:
            cache.clear()
            cache["key"] = key
        if name not in cache:
            cache[name] = compute()
        return cache[name]

    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self._cached("axes", super().axes)

    def view_matrix(self) -> np.ndarray:
        return self._cached("view", super().view_matrix)

    def projection_matrix(self) -> np.ndarray:
        return self._cached("projection", super().projection_matrix)

    def view_projection(self) -> np.ndarray:
        return self._cached("view_projection", super().view_projection)


def default_camera(mesh, size: tuple[int, int], view: str = "front") -> LiveCamera:
    """The camera a frame loop starts with (and the live app returns to on 'reset camera'): the
    preset ``view`` framing the portrait of ``mesh`` (``portrait_points``) at the aspect of ``size``."""
    return LiveCamera.preset(view, portrait_points(mesh), aspect=size[0] / max(1, size[1]))
