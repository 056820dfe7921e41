"""The studio backdrop: a neutral vertical gradient with a soft vignette, drawn as one triangle.

Drawn first with depth testing off, so it never occludes the head and costs one cheap fragment
per pixel. The gradient is a function of the pixel position only, so drawing it into a
multisampled target and into a plain one gives the same colour wherever nothing covers it
(``frame.py`` relies on that to draw it once into a cached plain framebuffer).
"""

from __future__ import annotations

import moderngl

from puppeteer.render.lights import Studio, srgb_to_linear
from puppeteer.render.programs import load_program, set_uniforms


class Background:
    """Draws the studio gradient into a framebuffer."""

    def __init__(self, ctx: moderngl.Context, studio: Studio | None = None) -> None:
        self.ctx = ctx
        self.studio = studio or Studio()
        self.program = load_program(ctx, "background.vert", "background.frag")
        self.vao = ctx.vertex_array(self.program, [])

    def draw(self, fbo: moderngl.Framebuffer) -> None:
        fbo.use()
        width, height = fbo.size
        set_uniforms(self.program,
                     u_top=srgb_to_linear(self.studio.background_top),
                     u_bottom=srgb_to_linear(self.studio.background_bottom),
                     u_aspect=(width / max(height, 1), 1.0))
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.vao.render(moderngl.TRIANGLES, vertices=3)

    def release(self) -> None:
        self.vao.release()
        self.program.release()
