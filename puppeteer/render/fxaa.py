"""FXAA, the post-process antialiasing of frames drawn without (or with fewer) MSAA samples.

On llvmpipe, 4x multisampling costs per sample: clearing, writing and resolving four samples of
every pixel of the face. FXAA 3.11 (shaders/fxaa.frag) instead finds the edges of the finished
frame by their luma contrast and blends across them. Drawn over a plain copy of the frame and
discarding every pixel that is not on an edge, the pass costs little beyond the edges: a
0-sample frame plus FXAA takes about half the CPU time of a 4x MSAA one (docs/takes.md).

The frame is drawn into ``source`` (a texture); ``apply`` copies it into the destination and runs
the pass inside a rectangle (where the face is; the backdrop is a smooth gradient, never an edge).
"""

from __future__ import annotations

import moderngl

from puppeteer.render.context import Rect
from puppeteer.render.programs import load_program, set_uniforms

SUBPIX = 0.75       # FXAA 3.11's default: sub-pixel aliasing removed (1 is softer, 0 sharper)
EDGE = 0.166        # its default edge threshold: the minimum local contrast, relative
EDGE_MIN = 0.0833   # and absolute (dark areas)


class Fxaa:
    """A colour texture + depth framebuffer to draw a frame into, and the pass that antialiases it."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], subpix: float = SUBPIX,
                 edge: float = EDGE, edge_min: float = EDGE_MIN) -> None:
        self.ctx = ctx
        self.size = (int(size[0]), int(size[1]))
        self.texture = ctx.texture(self.size, 4)
        self.texture.filter = moderngl.LINEAR, moderngl.LINEAR
        self.texture.repeat_x = self.texture.repeat_y = False
        self.depth = ctx.depth_renderbuffer(self.size)
        self.source = ctx.framebuffer(self.texture, self.depth)
        self.program = load_program(ctx, "background.vert", "fxaa.frag")
        set_uniforms(self.program, u_image=0, u_texel=(1.0 / self.size[0], 1.0 / self.size[1]),
                     u_subpix=subpix, u_edge=edge, u_edge_min=edge_min)
        self.vao = ctx.vertex_array(self.program, [])

    def apply(self, dst: moderngl.Framebuffer, rect: Rect | None) -> None:
        """``dst`` = the frame in ``source``, antialiased inside ``rect`` (None: nothing to do)."""
        self.ctx.copy_framebuffer(dst, self.source)
        if rect is None:
            return
        dst.use()
        old = dst.scissor
        dst.scissor = rect
        self.texture.use(0)
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        try:
            self.vao.render(moderngl.TRIANGLES, vertices=3)
        finally:
            dst.scissor = old

    def release(self) -> None:
        for obj in (self.vao, self.program, self.source, self.depth, self.texture):
            obj.release()
