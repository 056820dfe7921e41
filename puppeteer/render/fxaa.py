"""FXAA, the post-process antialiasing of frames drawn without (or with fewer) MSAA samples.

On llvmpipe, 4x multisampling costs per sample: clearing, writing and resolving four samples of
every pixel of the face. FXAA 3.11 (shaders/fxaa.frag) instead finds the edges of the finished
frame by their luma contrast and blends across them, at a cost per pixel, so it is made to cost
only near edges. llvmpipe runs every instruction of a shader for all the pixels of a SIMD batch
whatever the branches (and a discard) say, but it skips the shader for a batch that fails an
early depth test. So ``apply`` draws two passes over the face's rectangle:

1. fxaa_edges.frag, FXAA's own early-exit test (five lumas), writes depth 0 where a pixel is on an
   edge (2-3 % of the face's pixels, 5 % of its batches) into the destination's depth, cleared to 1;
2. fxaa.frag, the whole of FXAA, depth-tested against those marks: only edge batches run it.

The frame is drawn into ``source`` (a texture); ``apply`` copies it into the destination first
(the backdrop, a smooth gradient, is never an edge: it needs no pass).
"""

from __future__ import annotations

import moderngl

from puppeteer.render.context import Rect, clear_depth
from puppeteer.render.programs import load_program, set_uniforms

SUBPIX = 0.75       # FXAA 3.11's default: sub-pixel aliasing removed (1 is softer, 0 sharper)
EDGE = 0.166        # its default edge threshold: the minimum local contrast, relative
EDGE_MIN = 0.0833   # and absolute (dark areas)


class Fxaa:
    """A colour texture + depth framebuffer to draw a frame into, and the passes that antialias it."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], subpix: float = SUBPIX,
                 edge: float = EDGE, edge_min: float = EDGE_MIN) -> None:
        self.ctx = ctx
        self.size = (int(size[0]), int(size[1]))
        self.texture = ctx.texture(self.size, 4)
        self.texture.filter = moderngl.LINEAR, moderngl.LINEAR
        self.texture.repeat_x = self.texture.repeat_y = False
        self.depth = ctx.depth_renderbuffer(self.size)
        self.source = ctx.framebuffer(self.texture, self.depth)
        self.edges = load_program(ctx, "background.vert", "fxaa_edges.frag")
        self.program = load_program(ctx, "background.vert", "fxaa.frag")
        for program in (self.edges, self.program):
            set_uniforms(program, u_image=0, u_texel=(1.0 / self.size[0], 1.0 / self.size[1]),
                         u_subpix=subpix, u_edge=edge, u_edge_min=edge_min)
        self.edges_vao = ctx.vertex_array(self.edges, [])
        self.vao = ctx.vertex_array(self.program, [])

    def apply(self, dst: moderngl.Framebuffer, rect: Rect | None) -> None:
        """``dst`` = the frame in ``source``, antialiased inside ``rect`` (None: nothing to do).

        ``dst`` needs a depth buffer (the passes mark edges in it; its depth is left changed).
        """
        self.ctx.copy_framebuffer(dst, self.source)
        if rect is None:
            return
        dst.use()
        old, mask = dst.scissor, dst.color_mask
        dst.scissor = rect
        self.texture.use(0)
        ctx = self.ctx
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        ctx.enable(moderngl.DEPTH_TEST)
        try:
            clear_depth(dst, 1.0)
            ctx.depth_func = "1"                       # always: every pixel of the rectangle is tested
            dst.color_mask = (False, False, False, False)
            dst.use()                                  # masks take effect when the framebuffer is bound
            self.edges_vao.render(moderngl.TRIANGLES, vertices=3)
            dst.color_mask = mask
            dst.depth_mask = False
            dst.use()
            ctx.depth_func = ">"                       # the triangle is at depth 1: marked pixels only
            self.vao.render(moderngl.TRIANGLES, vertices=3)
        finally:
            dst.depth_mask = True
            dst.color_mask = mask
            dst.scissor = old
            dst.use()
            ctx.depth_func = "<"
            ctx.disable(moderngl.DEPTH_TEST)

    def release(self) -> None:
        for obj in (self.vao, self.edges_vao, self.program, self.edges, self.source, self.depth,
                    self.texture):
            obj.release()
