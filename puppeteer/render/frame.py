"""One frame into a multisampled target, paying for multisampling only where the face is.

On llvmpipe the cost of 4x MSAA is per sample and dominated by clearing and resolving the whole
multisampled buffer (at 1280x720 about 3 ms to clear and 5.5 ms to resolve, more than the face
itself). The face covers a third of the frame, so the frame is composed instead as:

1. the backdrop, drawn once per size into a plain framebuffer, is copied into the destination
   (a plain blit, about 0.1 ms);
2. inside the scissor rectangle around the face's projected bounding box (a conservative bound:
   the screen box of the projected corners contains the projection of everything inside), the
   multisampled buffer is cleared and the backdrop, skin and eyes are drawn;
3. only that rectangle is resolved into the destination.

The backdrop is a function of pixel position alone, so the inside and outside of the rectangle
meet without a seam, and edges inside it blend against the same backdrop colours.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from puppeteer.face.eyes import GazePose
from puppeteer.render.camera import Camera, box_corners
from puppeteer.render.context import OffscreenTarget, Rect
from puppeteer.render.scene import FaceScene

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
    """Composes frames of a scene into a destination framebuffer of a fixed size."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], samples: int = 4) -> None:
        self.ctx = ctx
        self.target = OffscreenTarget(ctx, size, samples)
        self.size = self.target.size
        self._backdrop: OffscreenTarget | None = None
        self._backdrop_of = None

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

        Returns the multisampled rectangle (None when the face is off screen).
        """
        dst = self.target.resolved if dst is None else dst
        rect = screen_rect(camera, *scene.bounds(), self.size)
        self.ctx.copy_framebuffer(dst, self._backdrop_for(scene))
        if rect is None:
            return None
        fbo = self.target.fbo if self.target.samples else dst
        fbo.use()
        fbo.scissor = rect
        try:
            fbo.clear(depth=1.0)
            scene.draw(camera, fbo, pose)
        finally:
            fbo.scissor = None
        self.target.resolve(dst, rect)
        return rect

    def read_image(self):
        """The last frame rendered into the target's own resolved framebuffer, as a PIL image."""
        return self.target.read_image(resolve=False)

    def release(self) -> None:
        self.target.release()
        if self._backdrop is not None:
            self._backdrop.release()
