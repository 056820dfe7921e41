"""The studio: a key/fill/back light rig, ambient sky and ground, and the background gradient.

Lights are given in camera space (x right, y up, z towards the viewer) and turned into world
directions each frame, so the rig travels with the camera like a photographer's lights: every
preset and every orbit of the live app gets the same modelling: a warm key high on the camera's
left, a weak cool fill from the right (about 1:7, so the face keeps its shape), and a back light
behind and above the head for the rim. The ambient is a dim sky/ground hemisphere. Colours are
linear RGB; the shaders light in linear space and encode sRGB at the very end, which is why the
numbers look small (linear 0.05 is sRGB 0.25).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from puppeteer.render.camera import Camera


def srgb_to_linear(c) -> tuple[float, float, float]:
    """An sRGB colour in 0..1 as linear RGB (the exact piecewise curve)."""
    c = np.asarray(c, dtype=np.float64)
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    r, g, b = (float(x) for x in lin)
    return r, g, b


@dataclass(frozen=True)
class Light:
    """A directional light: ``direction`` points from the subject towards the light."""

    direction: tuple[float, float, float]
    colour: tuple[float, float, float]
    intensity: float


@dataclass(frozen=True)
class Studio:
    """The light rig and the background of every render."""

    key: Light = Light((-0.72, 0.50, 0.48), (1.0, 0.95, 0.88), 1.6)
    fill: Light = Light((0.72, -0.05, 0.69), (0.85, 0.92, 1.0), 0.45)
    back: Light = Light((0.35, 0.45, -0.82), (1.0, 0.97, 0.92), 1.2)
    sky: tuple[float, float, float] = (0.05, 0.055, 0.065)
    ground: tuple[float, float, float] = (0.022, 0.02, 0.018)
    background_top: tuple[float, float, float] = field(default=(0.30, 0.32, 0.35))     # sRGB
    background_bottom: tuple[float, float, float] = field(default=(0.10, 0.105, 0.115))  # sRGB

    @property
    def lights(self) -> tuple[Light, Light, Light]:
        return (self.key, self.fill, self.back)

    def uniforms(self, camera: Camera) -> dict:
        """Uniform values shared by the skin and eye shaders for this camera."""
        dirs = [camera.to_view(light.direction) for light in self.lights]
        cols = [tuple(np.asarray(light.colour) * light.intensity) for light in self.lights]
        return {
            "u_light_dir": np.asarray(dirs, dtype=np.float32).tobytes(),
            "u_light_colour": np.asarray(cols, dtype=np.float32).tobytes(),
            "u_sky": self.sky,
            "u_ground": self.ground,
            "u_camera_pos": tuple(camera.position),
        }
