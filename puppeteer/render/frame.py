"""One frame into a destination framebuffer, paying for multisampling only where the face is.

On llvmpipe the cost of 4x MSAA is per sample: clearing, drawing into and resolving a whole
1280x720 multisampled buffer costs more than shading the face. The face covers a third of the
frame, so a frame is composed instead:

1. the backdrop, drawn once per size into a plain framebuffer, is copied into the destination
   (a plain blit, well under a millisecond);
2. inside the scissor rectangle around the face's projected bounding box (conservative: the
   screen box of the projected corners holds the projection of everything inside), the
   multisampled buffer is cleared to transparent and the skin and eyes are drawn;
3. one shader pass over that rectangle averages each pixel's samples (colour premultiplied by
   coverage, alpha the fraction of samples the face covered) and blends the result over the
   backdrop (ONE, ONE_MINUS_SRC_ALPHA): resolve and composite in one go.

Blending the averaged samples over the backdrop gives the same pixel as resolving samples of
face and backdrop together (both are the coverage-weighted mean), so silhouettes are
antialiased against the real backdrop without drawing it into the multisampled buffer at all.

Without multisampling the face is drawn straight over the copied backdrop inside the same
rectangle. With ``fxaa`` the frame is composed that way into a texture and FXAA (``fxaa.py``)
antialiases it into the destination: the export's default, half the CPU time of 4x MSAA.

At a render ``scale`` below 1 (``scale.py``) all of that happens at the scaled size into a
texture, and the face's rectangle is brought up to the destination's size with a Catmull-Rom
filter (shaders/upscale.frag) over the full-size backdrop; layers drawn after ``render`` (the
overlay, the panel) stay at the destination's own resolution. On a software rasteriser the
upscale is bilinear instead: there each of Catmull-Rom's nine texture reads over the face's
rectangle costs about 3 ms of CPU at 1280x720, more than the smaller face saves. ``set_scale`` switches scale
between frames; each scale's buffers are made once and kept.
"""

from __future__ import annotations

import math
from typing import Any

import moderngl
import numpy as np

from puppeteer.face.eyes import GazePose
from puppeteer.render.camera import Camera, box_corners
from puppeteer.render.context import OffscreenTarget, Rect, clear_depth, is_software
from puppeteer.render.fxaa import Fxaa
from puppeteer.render.programs import load_program, set_uniforms
from puppeteer.render.scale import quantise, scaled_size
from puppeteer.render.scene import FaceScene

UPSCALES = ("catmull-rom", "bilinear")
PAD = 2  # pixels around the projected box: covers the MSAA edge filter and rounding


def screen_rect(camera: Camera, lo: np.ndarray, hi: np.ndarray, size: tuple[int, int],
                pad: int = PAD) -> Rect | None:
    """Pixel rectangle (x, y, w, h) holding the projection of the box lo..hi, or None if empty.

    Falls back to the whole image when a corner is at or behind the camera plane.
    """
    width, height = size
    projected = camera.project(box_corners(lo, hi), size)
    if np.any(projected[:, 2] <= 1e-6):
        return (0, 0, width, height)
    x0 = max(0, math.floor(projected[:, 0].min()) - pad)
    y0 = max(0, math.floor(projected[:, 1].min()) - pad)
    x1 = min(width, math.ceil(projected[:, 0].max()) + pad)
    y1 = min(height, math.ceil(projected[:, 1].max()) + pad)
    if x1 <= x0 or y1 <= y0:
        return None
    return (x0, y0, x1 - x0, y1 - y0)


class FrameRenderer:
    """Composes frames of a scene into a destination framebuffer of a fixed size.

    ``scale`` (0.25..1, see ``scale.py``) draws the face at that fraction of ``size`` and
    upscales it with ``upscale`` ("catmull-rom" or "bilinear"; None: bilinear on a software
    rasteriser, else Catmull-Rom); ``set_scale`` changes it between frames.
    """

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], samples: int = 4,
                 fxaa: bool = False, scale: float = 1.0, upscale: str | None = None) -> None:
        if upscale is None:
            upscale = "bilinear" if is_software(str(ctx.info.get("GL_RENDERER", ""))) else "catmull-rom"
        if upscale not in UPSCALES:
            raise ValueError(f"unknown upscale filter {upscale!r}; valid: {', '.join(UPSCALES)}")
        self.upscale = upscale
        self.ctx = ctx
        self.target = OffscreenTarget(ctx, size, samples, sampleable=True)
        self.size = self.target.size
        self.samples = samples
        self.fxaa = Fxaa(ctx, self.size) if fxaa else None
        self.scale = 1.0
        self._scaled: dict[float, _Scaled] = {}
        self._upscale: moderngl.Program | None = None
        self._upscale_vao: moderngl.VertexArray | None = None
        self.set_scale(scale)
        self._backdrop: OffscreenTarget | None = None
        self._backdrop_of: Any = None
        self._composite = load_program(ctx, "background.vert", "composite.frag")
        set_uniforms(self._composite, u_samples_tex=0, u_samples=max(self.target.samples, 1))
        self._composite_vao = ctx.vertex_array(self._composite, [])

    def _backdrop_for(self, scene: FaceScene) -> moderngl.Framebuffer:
        if self._backdrop is None:
            self._backdrop = OffscreenTarget(self.ctx, self.size, samples=0)
        if self._backdrop_of is not scene.background:
            scene.background.draw(self._backdrop.fbo)
            self._backdrop_of = scene.background
        return self._backdrop.fbo

    def render(self, scene: FaceScene, camera: Camera, pose: GazePose | None = None,
               dst: moderngl.Framebuffer | None = None) -> Rect | None:
        """Draw one frame into ``dst`` (default: the target's resolved framebuffer).

        Returns the face's rectangle, the one multisampled and antialiased (None when the face
        is off screen). With FXAA, ``dst`` needs a depth buffer (the pass marks edges in it).
        """
        dst = self.target.resolved if dst is None else dst
        if self.scale < 1.0:
            return self._render_scaled(scene, camera, pose, dst)
        if self.fxaa is None:
            return self._compose(scene, camera, pose, dst)
        rect = self._compose(scene, camera, pose, self.fxaa.source)
        self.fxaa.apply(dst, rect)
        return rect

    def set_scale(self, scale: float) -> None:
        """Draw the next frames at ``scale`` (quantised; 1: at the full size, no upscale)."""
        scale = quantise(scale)
        self.scale = scale
        if scale < 1.0 and scale not in self._scaled:
            size = scaled_size(self.size, scale)
            self._scaled[scale] = _Scaled(self.ctx, size, self.samples, self.fxaa is not None)
        if scale < 1.0 and self._upscale is None:
            defines = ("BILINEAR",) if self.upscale == "bilinear" else ()
            program = load_program(self.ctx, "background.vert", "upscale.frag", defines=defines)
            set_uniforms(program, u_image=0, u_dst_size=self.size)
            self._upscale, self._upscale_vao = program, self.ctx.vertex_array(program, [])

    def _render_scaled(self, scene: FaceScene, camera: Camera, pose: GazePose | None,
                       dst: moderngl.Framebuffer) -> Rect | None:
        """The frame at ``scale`` into its texture, then its face rectangle upscaled into ``dst``
        over the full-size backdrop."""
        low = self._scaled[self.scale]
        assert self._upscale is not None and self._upscale_vao is not None   # made by set_scale
        drawn = low.frames.render(scene, camera, pose, dst=low.fbo)
        # The blit honours the scissor box, which is the state of the framebuffer bound last
        # (the scaled one, smaller): bind dst first so the whole backdrop is copied.
        backdrop = self._backdrop_for(scene)
        dst.use()
        self.ctx.copy_framebuffer(dst, backdrop)
        rect = screen_rect(camera, *scene.bounds(), self.size, pad=PAD + math.ceil(2 / self.scale))
        if drawn is None or rect is None:
            return None
        dst.use()
        old = dst.scissor
        dst.scissor = rect
        low.texture.use(0)
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        set_uniforms(self._upscale, u_src_size=low.size)      # absent from the bilinear variant
        try:
            self._upscale_vao.render(moderngl.TRIANGLES, vertices=3)
        finally:
            dst.scissor = old
        return rect

    def _compose(self, scene: FaceScene, camera: Camera, pose: GazePose | None,
                 dst: moderngl.Framebuffer) -> Rect | None:
        """The backdrop, and the face inside its rectangle (multisampled if the target is)."""
        rect = screen_rect(camera, *scene.bounds(), self.size)
        self.ctx.copy_framebuffer(dst, self._backdrop_for(scene))
        if rect is None:
            return None
        if not self.target.samples:
            dst.use()
            old = dst.scissor
            dst.scissor = rect
            try:
                clear_depth(dst)
                scene.draw(camera, dst, pose, background=False)
            finally:
                dst.scissor = old
            return rect
        fbo = self.target.fbo
        fbo.use()
        fbo.scissor = rect
        try:
            fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
            scene.draw(camera, fbo, pose, background=False)
        finally:
            fbo.scissor = None
        self._resolve_over(dst, rect)
        return rect

    def _resolve_over(self, dst: moderngl.Framebuffer, rect: Rect) -> None:
        """Average the samples inside ``rect`` and blend them over ``dst`` (premultiplied)."""
        dst.use()
        old = dst.scissor
        dst.scissor = rect
        assert self.target.colour_texture is not None     # made sampleable for compositing
        self.target.colour_texture.use(0)
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA
        try:
            self._composite_vao.render(moderngl.TRIANGLES, vertices=3)
        finally:
            self.ctx.disable(moderngl.BLEND)
            self.ctx.blend_func = moderngl.DEFAULT_BLENDING  # type: ignore[assignment]  # moderngl-stubs: DEFAULT_BLENDING is typed as an int
            dst.scissor = old

    def read_image(self):
        """The last frame rendered into the target's own resolved framebuffer, as a PIL image."""
        return self.target.read_image(resolve=False)

    def release(self) -> None:
        for low in self._scaled.values():
            low.release()
        self._scaled.clear()
        if self._upscale is not None and self._upscale_vao is not None:
            self._upscale_vao.release()
            self._upscale.release()
        self.target.release()
        if self.fxaa is not None:
            self.fxaa.release()
        if self._backdrop is not None:
            self._backdrop.release()
        for obj in (self._composite_vao, self._composite):
            obj.release()


class _Scaled:
    """One render scale's buffers: a frame renderer at the scaled size and the texture it fills."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], samples: int, fxaa: bool) -> None:
        self.size = size
        self.frames = FrameRenderer(ctx, size, samples, fxaa=fxaa)
        self.texture = ctx.texture(size, 4)
        self.texture.filter = moderngl.LINEAR, moderngl.LINEAR
        self.texture.repeat_x = self.texture.repeat_y = False
        self.depth = ctx.depth_renderbuffer(size)
        self.fbo = ctx.framebuffer(self.texture, self.depth)

    def release(self) -> None:
        self.frames.release()
        for obj in (self.fbo, self.depth, self.texture):
            obj.release()
