"""Where the live loop draws: a GLFW window, or an offscreen EGL framebuffer of the same size.

Both give the loop the same five things: a moderngl context, a framebuffer to draw the frame
into (``fbo``), its size in pixels, ``present()`` (swap buffers; offscreen: finish the GL work,
so frame times and latencies mean the same), and window input as ``WindowInput`` records. The
offscreen surface takes input only from ``inject`` (tests drive keys and the mouse through it),
so one loop serves the stage, a test, a server and a streaming pipeline.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from typing import Callable

import moderngl
import numpy as np
from PIL import Image

from puppeteer.errors import UserError
from puppeteer.render.background import straight_alpha
from puppeteer.render.context import OffscreenTarget, headless_context


def _gl_flush():
    """glFlush: hands the queued draw calls to llvmpipe's threads now rather than at the read."""
    try:
        lib = ctypes.CDLL(ctypes.util.find_library("OpenGL") or "libOpenGL.so.0")
        return lib.glFlush
    except (OSError, AttributeError):   # no GLVND library: the read flushes, a little later
        return lambda: None


gl_flush = _gl_flush()


def read_image(fbo: moderngl.Framebuffer, alpha: bool = False) -> Image.Image:
    """What ``fbo`` holds now, as a PIL RGB image (top row first); with ``alpha`` (a frame drawn
    over a transparent backdrop, premultiplied) an RGBA image with straight alpha, as PNG stores it."""
    width, height = fbo.size
    components = 4 if alpha else 3
    data = fbo.read(components=components, alignment=1)
    pixels = np.frombuffer(data, np.uint8).reshape(height, width, components)[::-1]
    if alpha:
        return Image.fromarray(straight_alpha(pixels), "RGBA")
    return Image.fromarray(np.ascontiguousarray(pixels), "RGB")


class OffscreenSurface:
    """A plain framebuffer in a headless EGL context (or in ``ctx`` if one is given).

    ``wait``: ``present()`` waits for the frame's GL work to finish (frame times and latencies
    mean what they mean in a window); False only flushes it, so the caller can solve the next
    frame while the rasterizer draws this one (an export's ``Readback`` reads it later).
    """

    is_window = False

    def __init__(self, size: tuple[int, int], ctx: moderngl.Context | None = None, wait: bool = True) -> None:
        self.wait = wait
        self._own_ctx = ctx is None
        self.ctx = headless_context() if ctx is None else ctx
        self.target = OffscreenTarget(self.ctx, size, samples=0)
        self.fbo = self.target.resolved
        self.size = self.target.size
        self.window_size = self.size
        self.should_close = False
        self.fullscreen = False
        self._handler: Callable | None = None

    def set_input_handler(self, handler: Callable) -> None:
        self._handler = handler

    def inject(self, event) -> None:
        """Deliver a WindowInput as if a window had received it (tests, scripted runs)."""
        if self._handler is not None:
            self._handler(event)

    def poll(self) -> None:
        pass

    def present(self) -> None:
        if self.wait:
            self.ctx.finish()
        else:
            gl_flush()

    def set_fullscreen(self, on: bool, monitor: int = 0) -> None:
        raise UserError("fullscreen needs a window; this run is --offscreen")

    def request_close(self) -> None:
        self.should_close = True

    def close(self) -> None:
        self.target.release()
        if self._own_ctx:
            self.ctx.release()


class WindowSurface:
    """A GLFW window (vsync as asked) with the default framebuffer as ``fbo``."""

    is_window = True

    def __init__(self, size: tuple[int, int], title: str = "puppeteer", vsync: bool = True,
                 fullscreen: bool = False, monitor: int = 0, visible: bool = True) -> None:
        from puppeteer.render.window import GlfwWindow  # noqa: PLC0415 - the only module that imports glfw: offscreen runs never load it
        self.window = GlfwWindow(size, title=title, vsync=vsync, visible=visible)
        self.ctx = self.window.ctx
        self.monitor = monitor
        if fullscreen:
            try:
                self.window.set_fullscreen(True, monitor)
            except Exception:
                self.window.close()
                raise
            self.window.poll_events()
        self._sync()

    def _sync(self) -> None:
        self.fbo = self.window.refresh_framebuffer()
        self.size = self.window.framebuffer_size
        self.window_size = self.window.window_size

    def set_input_handler(self, handler: Callable) -> None:
        self.window.set_input_handler(handler)

    def poll(self) -> None:
        self.window.poll_events()
        if self.window.framebuffer_size != self.size:
            self._sync()

    def present(self) -> None:
        self.window.swap()

    @property
    def should_close(self) -> bool:
        return self.window.should_close

    @property
    def fullscreen(self) -> bool:
        return self.window.fullscreen

    def set_fullscreen(self, on: bool, monitor: int | None = None) -> None:
        self.window.set_fullscreen(on, self.monitor if monitor is None else monitor)
        self.window.poll_events()
        self._sync()

    def request_close(self) -> None:
        self.window.request_close()

    def close(self) -> None:
        self.window.close()


def display_available() -> bool:
    """Whether a window could be opened at all (an X or Wayland display is named)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
