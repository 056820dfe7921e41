"""Where drawing goes, kept apart from what is drawn: a headless GL context and offscreen targets.

The renderers in this package take a moderngl context and a framebuffer from their caller and
never create either, so the same drawing code serves an EGL context without a display (tests,
``puppeteer render``, batch export) and a GLFW window (``window.py``, the live app).

``OffscreenTarget`` is the multisampled framebuffer the renderers draw into: colour and depth
renderbuffers with ``samples`` samples per pixel, resolved into a plain framebuffer that can be
read back (or blitted into a window's framebuffer). A resolve can be limited to a rectangle, which
is what lets ``frame.py`` pay for multisampling only where the face is.
"""

from __future__ import annotations

import os

import moderngl
import numpy as np
from PIL import Image

from puppeteer.errors import UserError

Rect = tuple[int, int, int, int]  # x, y, width, height in pixels, origin bottom-left (GL)


class RenderUnavailable(UserError):
    """OpenGL could not be set up on this machine (no EGL, no Mesa, no display)."""


SOFTWARE = ("llvmpipe", "softpipe", "swrast", "swiftshader", "software rasterizer")
MAX_DEVICES = 8
DEVICE_ENV = "PUPPETEER_EGL_DEVICE"


def is_software(renderer: str) -> bool:
    """Whether a GL_RENDERER string names a software rasteriser (Mesa llvmpipe and the like)."""
    name = renderer.lower()
    return any(word in name for word in SOFTWARE)


def pick_device(create, devices: int = MAX_DEVICES):
    """The context of the first EGL device with a hardware renderer, else of the first device.

    ``create(index)`` makes a context on EGL device ``index`` (raising when there is none). EGL
    lists every device the drivers offer, in an order of their choosing: on a machine with an
    NVIDIA GPU and Mesa both installed, device 0 may well be Mesa's software rasteriser, which
    would quietly draw every frame on the CPU. A software context is kept only until a hardware
    one is found; the first error ends the search (devices are numbered without gaps).
    """
    fallback, error = None, None
    for index in range(devices):
        try:
            ctx = create(index)
        except Exception as exc:  # noqa: BLE001 - moderngl raises bare Exception for every loader failure
            error = exc
            break
        if not is_software(str(ctx.info.get("GL_RENDERER", ""))):
            if fallback is not None:
                fallback.release()
            return ctx
        if fallback is None:
            fallback = ctx
        else:
            ctx.release()
    if fallback is None:
        raise error if error is not None else RuntimeError("no EGL device")
    return fallback


def headless_context(require: tuple[int, int] = (3, 3)) -> moderngl.Context:
    """A standalone OpenGL core context through EGL: no window, no display needed.

    On a machine with a GPU the context is on the GPU (``pick_device``); Mesa's llvmpipe
    provides one on machines without. ``PUPPETEER_EGL_DEVICE=N`` picks EGL device N instead.
    Raises RenderUnavailable with one line (what failed and which packages provide it) when EGL
    or GL is missing.
    """
    version = require[0] * 100 + require[1] * 10

    def create(index: int) -> moderngl.Context:
        # moderngl-stubs type every keyword as a settings dict; moderngl takes backend as a string
        # and device_index as an int (moderngl docs)
        options: dict = {"require": version, "backend": "egl", "device_index": index}
        return moderngl.create_standalone_context(**options)

    chosen = os.environ.get(DEVICE_ENV, "").strip()
    try:
        if chosen:
            if not chosen.isdigit():
                raise UserError(f"{DEVICE_ENV}={chosen!r} is not an EGL device number (0, 1, ...)")
            return create(int(chosen))
        return pick_device(create)
    except UserError:
        raise
    except Exception as exc:  # noqa: BLE001 - moderngl raises bare Exception for every loader failure
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise RenderUnavailable(
            f"headless OpenGL {require[0]}.{require[1]} unavailable through EGL ({reason}); "
            "install Mesa's EGL and GL drivers (Debian: libegl1 libgl1-mesa-dri)") from None


def check_samples(ctx: moderngl.Context, samples: int) -> int:
    """Validate a multisample count against what the context supports (0 or 1: none)."""
    if samples in (0, 1):
        return 0
    if samples < 0 or samples & (samples - 1) or samples > ctx.max_samples:
        valid = ", ".join(str(s) for s in (0, 2, 4, 8, 16) if s <= ctx.max_samples)
        raise UserError(f"unsupported MSAA sample count {samples}; valid: {valid}")
    return samples


def clear_depth(fbo: moderngl.Framebuffer, depth: float = 1.0) -> None:
    """Clear the depth of ``fbo`` inside its scissor box, keeping its colour."""
    mask = fbo.color_mask
    fbo.color_mask = (False, False, False, False)   # takes effect as clear binds the framebuffer
    try:
        fbo.clear(depth=depth)
    finally:
        fbo.color_mask = mask
        fbo.use()


class OffscreenTarget:
    """A multisampled colour+depth framebuffer and the plain one it resolves into.

    Draw into ``fbo``; ``resolve()`` averages the samples into ``resolved`` (or into another
    framebuffer of the same size, e.g. a window's); ``read_image()`` resolves and reads back.
    With ``samples`` 0 or 1 there is no multisampling and ``fbo`` is ``resolved`` itself. With
    ``sampleable`` the multisampled colour is a texture (``colour_texture``) that a shader can
    resolve itself (``frame.py`` does, blending as it goes).
    """

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], samples: int = 4,
                 sampleable: bool = False) -> None:
        width, height = int(size[0]), int(size[1])
        if width < 1 or height < 1:
            raise UserError(f"image size {width}x{height} must be at least 1x1")
        self.ctx = ctx
        self.size = (width, height)
        self.samples = check_samples(ctx, samples)
        self._owned: list = []
        self.resolved, _ = self._framebuffer(0, False)
        self.colour_texture: moderngl.Texture | None = None
        if self.samples:
            self.fbo, self.colour_texture = self._framebuffer(self.samples, sampleable)
        else:
            self.fbo = self.resolved

    def _framebuffer(self, samples: int, sampleable: bool):
        """A colour+depth framebuffer; with ``sampleable`` the colour is a (multisample) texture
        that shaders can read sample by sample, else a renderbuffer."""
        colour: moderngl.Texture | moderngl.Renderbuffer
        if sampleable:
            colour = self.ctx.texture(self.size, 4, samples=samples)
        else:
            colour = self.ctx.renderbuffer(self.size, 4, samples=samples)
        depth = self.ctx.depth_renderbuffer(self.size, samples=samples)
        fbo = self.ctx.framebuffer(colour, depth)
        self._owned += [fbo, colour, depth]
        return fbo, (colour if sampleable else None)

    def resolve(self, dst: moderngl.Framebuffer | None = None, rect: Rect | None = None) -> None:
        """Average the samples of ``fbo`` into ``dst`` (default ``resolved``), inside ``rect``.

        The blit honours the scissor box, so a rectangle costs in proportion to its area.
        """
        dst = self.resolved if dst is None else dst
        if dst is self.fbo:
            return
        # The scissor box is global GL state, set by whichever framebuffer is bound: bind dst.
        dst.use()
        old = dst.scissor
        dst.scissor = rect
        self.ctx.copy_framebuffer(dst, self.fbo)
        dst.scissor = old

    def read_pixels(self, resolve: bool = True) -> np.ndarray:
        """(height, width, 3) uint8 RGB of the resolved image, top row first.

        ``resolve=False`` reads what an earlier (e.g. rectangle-limited) resolve left there.
        """
        if resolve:
            self.resolve()
        data = self.resolved.read(components=3, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(self.size[1], self.size[0], 3)[::-1].copy()

    def read_image(self, resolve: bool = True) -> Image.Image:
        """The resolved image as a PIL RGB image (top row first, as image files expect)."""
        return Image.fromarray(self.read_pixels(resolve), "RGB")

    def release(self) -> None:
        for obj in self._owned:
            obj.release()
        self._owned.clear()

    def __enter__(self) -> "OffscreenTarget":
        return self

    def __exit__(self, *exc) -> None:
        self.release()
