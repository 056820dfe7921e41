"""Draws the two eyeballs (paper 2.3) with their own shader, behind the face's eye openings.

One unit UV sphere is uploaded once and drawn per eye with that eye's centre, radius and gaze
rotation (a ``GazePose`` from ``puppeteer.face.eyes``). The sphere's poles lie on the local y
axis so the iris, around +z, falls on regular quads rather than on a pole's fan of slivers.
The eyelids and the skin around the openings hide what a real socket hides; depth testing does
the rest.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from puppeteer.face.eyes import SIDES, EyeModel, GazePose
from puppeteer.render.camera import Camera, gl
from puppeteer.render.lights import Studio, srgb_to_linear
from puppeteer.render.programs import load_program, set_uniforms

SCLERA = (0.86, 0.84, 0.83)   # sRGB; the shader tints it pink towards the edge
CORNEA_RADIUS = 0.65          # cornea sphere radius in eyeball radii (7.8 mm on a 12 mm ball)
SEEDS = {"right": 3.7, "left": 11.3}


def uv_sphere(rings: int = 12, segments: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """(V, 3) float32 unit-sphere points with poles on +-y, and (T, 3) int32 triangles (CCW out)."""
    theta = np.linspace(0.0, math.pi, rings + 1)            # from +y down to -y
    phi = np.linspace(0.0, 2.0 * math.pi, segments + 1)     # around y, seam duplicated
    t, f = np.meshgrid(theta, phi, indexing="ij")
    pts = np.stack([np.sin(t) * np.sin(f), np.cos(t), np.sin(t) * np.cos(f)], axis=-1)
    idx = np.arange((rings + 1) * (segments + 1)).reshape(rings + 1, segments + 1)
    a, b = idx[:-1, :-1], idx[1:, :-1]
    c, d = idx[1:, 1:], idx[:-1, 1:]
    tris = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return pts.reshape(-1, 3).astype(np.float32), tris.astype(np.int32)


class EyeRenderer:
    """Both eyeballs on the GPU; ``draw`` takes the frame's gaze pose."""

    def __init__(self, ctx: moderngl.Context, eyes: EyeModel, iris: str | None = None,
                 studio: Studio | None = None) -> None:
        self.ctx = ctx
        self.eyes = eyes
        self.studio = studio or Studio()
        self.program = load_program(ctx, "eye.vert", "eye.frag")
        pts, tris = uv_sphere()
        self.vbo = ctx.buffer(pts.tobytes())
        self.ibo = ctx.buffer(tris.tobytes())
        self.vao = ctx.vertex_array(self.program, [(self.vbo, "3f", "in_position")],
                                    index_buffer=self.ibo, index_element_size=4)
        cfg = eyes.config
        iris_sin = cfg.iris_radius / cfg.radius
        cornea_z = math.sqrt(1.0 - iris_sin ** 2) - math.sqrt(CORNEA_RADIUS ** 2 - iris_sin ** 2)
        set_uniforms(self.program, u_radius=cfg.radius, u_iris_sin=iris_sin,
                     u_pupil=cfg.pupil_radius / cfg.iris_radius,
                     u_cornea_z=cornea_z,
                     u_sclera=srgb_to_linear(SCLERA), u_forward=(0.0, 0.0, 1.0))
        self.set_iris(iris)

    def set_iris(self, name: str | None) -> None:
        """Change the iris colour to a name from configs/face/eyes.toml (UserError if unknown)."""
        colour = self.eyes.config.iris(name)
        set_uniforms(self.program, u_iris_inner=srgb_to_linear(colour.pupil_side),
                     u_iris_outer=srgb_to_linear(colour.outer),
                     u_limbus=srgb_to_linear(colour.limbus))

    def draw(self, camera: Camera, fbo: moderngl.Framebuffer, pose: GazePose | None = None) -> None:
        """Draw both eyes into ``fbo`` rotated by ``pose`` (straight ahead if None)."""
        pose = pose or GazePose()
        fbo.use()
        set_uniforms(self.program, u_view_proj=gl(camera.view_projection()),
                     **self.studio.uniforms(camera))
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.enable(moderngl.CULL_FACE)
        for side in SIDES:
            eye = self.eyes.eyes[side]
            set_uniforms(self.program, u_centre=tuple(eye.centre), u_seed=SEEDS[side],
                         u_rotation=gl(pose[side].matrix))
            self.vao.render(moderngl.TRIANGLES)
        self.ctx.disable(moderngl.CULL_FACE)

    def release(self) -> None:
        for obj in (self.vao, self.vbo, self.ibo, self.program):
            obj.release()
