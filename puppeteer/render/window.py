"""A GLFW window with an OpenGL 3.3 core context, for the live app.

This is the only module that imports glfw. It creates the window and the moderngl context and
hands both to the same drawing code the headless path uses: the live loop renders a frame with
``FrameRenderer.render(scene, camera, pose, dst=window.fbo)`` (multisampled offscreen, resolved
into the window's framebuffer) and calls ``swap()``. The default framebuffer itself is not
multisampled, so the picture is the same in a window and in a PNG, whatever visuals the display
offers. Input polling is explicit (``poll_events``), never hidden inside ``swap``.

Works on a real display and under Xvfb (the tests open windows there). One process draws
either into windows or headless, not both on one thread: libglvnd refuses to make a GLX context
current while an EGL one is current on the same thread, and Xlib then ends the process; the
window checks for that first and says so in one line instead.
"""

from __future__ import annotations

import ctypes
import ctypes.util

import glfw
import moderngl

from puppeteer.render.context import RenderUnavailable

_open_windows = 0   # GLFW is initialised while at least one window is open
_last_error = ""


def _remember_error(code: int, description) -> None:
    global _last_error
    _last_error = description.decode() if isinstance(description, bytes) else str(description)


def egl_context_current() -> bool:
    """True when an EGL context (e.g. ``headless_context()``) is current on this thread."""
    name = ctypes.util.find_library("EGL") or "libEGL.so.1"
    try:
        egl = ctypes.CDLL(name)
    except OSError:
        return False
    egl.eglGetCurrentContext.restype = ctypes.c_void_p
    return bool(egl.eglGetCurrentContext())


class GlfwWindow:
    """An on-screen window and its moderngl context.

    Args:
        size: (width, height) of the window in screen coordinates.
        title: window title.
        vsync: wait for the display's refresh in ``swap`` (off to measure frame rates).
        visible: show the window (hidden windows still render, e.g. for tests).
    """

    def __init__(self, size: tuple[int, int] = (1280, 720), title: str = "puppeteer",
                 vsync: bool = True, visible: bool = True) -> None:
        global _open_windows
        if egl_context_current():
            raise RenderUnavailable("cannot open a window on a thread with a current headless (EGL) "
                                    "context; draw windows and headless frames in separate processes")
        glfw.set_error_callback(_remember_error)
        if not glfw.init():
            raise RenderUnavailable(f"cannot open a window: GLFW failed to initialise "
                                    f"({_last_error or 'no display'}); is DISPLAY set?")
        glfw.default_window_hints()
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        glfw.window_hint(glfw.SAMPLES, 0)
        glfw.window_hint(glfw.VISIBLE, bool(visible))
        self.handle = glfw.create_window(int(size[0]), int(size[1]), title, None, None)
        if not self.handle:
            if _open_windows == 0:
                glfw.terminate()
            raise RenderUnavailable(f"cannot open a {size[0]}x{size[1]} OpenGL 3.3 core window "
                                    f"({_last_error or 'unknown GLFW error'})")
        _open_windows += 1
        glfw.make_context_current(self.handle)
        glfw.swap_interval(1 if vsync else 0)
        self.ctx = moderngl.create_context(require=330)
        self.fbo = self.ctx.detect_framebuffer()
        self._closed = False

    @property
    def framebuffer_size(self) -> tuple[int, int]:
        """Size in pixels of the drawable area (differs from the window size on HiDPI)."""
        width, height = glfw.get_framebuffer_size(self.handle)
        return int(width), int(height)

    def refresh_framebuffer(self) -> moderngl.Framebuffer:
        """Re-detect the default framebuffer after a resize; returns it."""
        self.fbo = self.ctx.detect_framebuffer()
        return self.fbo

    @property
    def should_close(self) -> bool:
        return bool(glfw.window_should_close(self.handle))

    def request_close(self) -> None:
        glfw.set_window_should_close(self.handle, True)

    def poll_events(self) -> None:
        """Process pending window events (keys, mouse, resize) without waiting."""
        glfw.poll_events()

    def swap(self) -> None:
        """Show the frame drawn into ``fbo``."""
        glfw.swap_buffers(self.handle)

    def close(self) -> None:
        """Destroy the window (and shut GLFW down with the last one). Safe to call twice."""
        global _open_windows
        if self._closed:
            return
        self._closed = True
        self.ctx.release()
        glfw.destroy_window(self.handle)
        _open_windows -= 1
        if _open_windows == 0:
            glfw.terminate()

    def __enter__(self) -> "GlfwWindow":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
