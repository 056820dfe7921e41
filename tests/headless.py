"""GL test helpers: a test head mesh and the backdrop, mask and projection helpers of the render tests.

``egg_head`` is an ellipsoid "head" FaceMesh about 16 cm wide and 24 cm tall with two eye
openings, a mouth opening, lip and brow tint and the eye-centre landmarks, so the renderer can be
tested without the real head. The fixtures built on these (gl_ctx, egg, renderer, xvfb_display)
are in conftest.py.
"""

from __future__ import annotations

import math

import numpy as np
from puppeteer.face.mesh import FaceMesh

SEMI_AXES = (8.0, 12.0, 10.0)
EYE_X, EYE_Y = 3.2, 2.5
EYE_HOLE = (1.35, 0.6)          # half-width and half-height of each eye opening, cm
MOUTH_Y, MOUTH_HOLE = -5.0, (2.4, 0.35)


def surface_z(x: float, y: float) -> float:
    a, b, c = SEMI_AXES
    return c * math.sqrt(max(0.0, 1.0 - (x / a) ** 2 - (y / b) ** 2))


def egg_head(rings: int = 64, segments: int = 96, eyeball_radius: float = 1.2) -> FaceMesh:
    """An ellipsoid head with eye and mouth openings (triangles removed) and fake landmarks."""
    a, b, c = SEMI_AXES
    theta = np.linspace(0.0, math.pi, rings + 1)
    phi = np.linspace(0.0, 2.0 * math.pi, segments, endpoint=False)
    t, f = np.meshgrid(theta[1:-1], phi, indexing="ij")
    body = np.stack([a * np.sin(t) * np.sin(f), b * np.cos(t), c * np.sin(t) * np.cos(f)], -1).reshape(-1, 3)
    vertices = np.vstack([[0.0, b, 0.0], body, [0.0, -b, 0.0]])
    ring = lambda i: 1 + i * segments + (np.arange(segments) + 0) % segments  # noqa: E731
    tris = []
    top, bottom = 0, len(vertices) - 1
    r0 = ring(0)
    tris += [[top, r0[j], r0[(j + 1) % segments]] for j in range(segments)]
    for i in range(rings - 2):
        u, d = ring(i), ring(i + 1)
        for j in range(segments):
            k = (j + 1) % segments
            tris += [[u[j], d[j], d[k]], [u[j], d[k], u[k]]]
    rl = ring(rings - 2)
    tris += [[bottom, rl[(j + 1) % segments], rl[j]] for j in range(segments)]
    tris = np.array(tris, dtype=np.int32)
    centroid = vertices[tris].mean(axis=1)

    def inside(cx, cy, hw, hh):
        return (centroid[:, 2] > 0) & (((centroid[:, 0] - cx) / hw) ** 2 + ((centroid[:, 1] - cy) / hh) ** 2 < 1)

    holes = inside(EYE_X, EYE_Y, *EYE_HOLE) | inside(-EYE_X, EYE_Y, *EYE_HOLE) | inside(0.0, MOUTH_Y, *MOUTH_HOLE)
    tris = tris[~holes]
    x, y, z = vertices.T
    front = z > 0
    lip = front * np.exp(-((x / 2.6) ** 4) - ((y - MOUTH_Y) / 0.8) ** 2)
    across = (y - EYE_Y - 1.6) / 0.35                        # brow coordinates (FaceMesh.tint)
    beyond = np.maximum(np.abs(np.abs(x) - EYE_X) - 1.6, 0) / 0.4 + 4.0 * (1 - front)
    tint = np.clip(np.stack([lip, across, beyond], -1), -4, 4).astype(np.float32)
    n = len(vertices)
    eye_z = surface_z(EYE_X, EYE_Y) - eyeball_radius - 0.45   # wholly inside the curved shell
    landmarks = {
        "eye_right_center": np.array([-EYE_X, EYE_Y, eye_z]),
        "eye_left_center": np.array([EYE_X, EYE_Y, eye_z]),
        "nose_tip": np.array([0.0, 0.0, c]),
        "mouth_corner_right": np.array([-MOUTH_HOLE[0], MOUTH_Y, surface_z(MOUTH_HOLE[0], MOUTH_Y)]),
        "mouth_corner_left": np.array([MOUTH_HOLE[0], MOUTH_Y, surface_z(MOUTH_HOLE[0], MOUTH_Y)]),
    }
    return FaceMesh(vertices=vertices, triangles=tris, region=np.full(n, 11, np.int8),
                    subregions={name: np.zeros(n, bool) for name in ("lower_lip", "upper_lip", "eyebrows")},
                    tint=tint, landmarks=landmarks)


def backdrop(ctx, size) -> np.ndarray:
    """(H, W, 3) uint8 image of the studio background alone, for telling the head apart."""
    from puppeteer.render.background import Background
    from puppeteer.render.context import OffscreenTarget

    bg = Background(ctx)
    with OffscreenTarget(ctx, size, samples=0) as target:
        bg.draw(target.fbo)
        pixels = target.read_pixels()
    bg.release()
    return pixels


def foreground(image, background: np.ndarray, tolerance: int = 4) -> np.ndarray:
    """(H, W) bool mask of pixels that are not the background (beyond its one-step dither)."""
    a = np.asarray(image, dtype=np.int16)
    return np.abs(a - background.astype(np.int16)).max(axis=2) > tolerance


def to_image_xy(camera, points, size) -> np.ndarray:
    """(N, 2) pixel column and row (row 0 at the top, as in images) of world points."""
    p = camera.project(np.asarray(points, float).reshape(-1, 3), size)
    return np.c_[p[:, 0], size[1] - p[:, 1]]


def without_lashes(renderer) -> None:
    """Take the eyelashes (render/lashes.py) out of an OffscreenRenderer's scene: for tests that
    find the irises as the dark pixels over the eyeball, where the lashes' strands are dark too."""
    renderer.scene.lashes.release()
    renderer.scene.lashes = None
