"""A GLFW window with an OpenGL 3.3 core context, for the live app.

This is the only module that imports glfw. It creates the window and the moderngl context and
hands both to the same drawing code the headless path uses: the live loop renders a frame with
``FrameRenderer.render(scene, camera, pose, dst=window.fbo)`` (multisampled offscreen, resolved
into the window's framebuffer) and calls ``swap()``. The default framebuffer itself is not
multisampled, so the picture is the same in a window and in a PNG, whatever visuals the display
offers. Input polling is explicit (``poll_events``), never hidden inside ``swap``.

Keyboard and mouse reach the app as plain ``WindowInput`` records (key names such as "a",
"f11", "escape"; buttons "left", "right", "middle") through ``set_input_handler``, so the live
app and its GUI never import glfw either. ``set_fullscreen`` moves the window onto a monitor and
back.

Works on a real display and under Xvfb (the tests open windows there). One process draws
either into windows or headless, not both on one thread: libglvnd refuses to make a GLX context
current while an EGL one is current on the same thread, and Xlib then ends the process; the
window checks for that first and says so in one line instead.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from dataclasses import dataclass
from typing import Callable

import glfw
import moderngl

from puppeteer.render.context import RenderUnavailable


@dataclass(frozen=True, slots=True)
class WindowInput:
    """One keyboard or mouse happening, in glfw-free terms.

    kind: "key", "char", "button", "cursor", "scroll", "resize", "focus".
    name: key name ("a", "1", "f11", "escape", "left_shift" ...) or button name ("left").
    action: "press", "release" or "repeat" for keys and buttons; "" otherwise.
    mods: frozenset of "shift", "ctrl", "alt", "super" held.
    x, y: cursor position (window coordinates, origin top-left), scroll offsets, new size, or
        focus (x = 1 focused); char: the typed code point for "char".
    """

    kind: str
    name: str = ""
    action: str = ""
    mods: frozenset = frozenset()
    x: float = 0.0
    y: float = 0.0
    char: int = 0


def _key_names() -> dict[int, str]:
    names = {getattr(glfw, f"KEY_{c}"): c.lower() for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"}
    names.update({getattr(glfw, f"KEY_F{i}"): f"f{i}" for i in range(1, 13)})
    names.update({getattr(glfw, f"KEY_KP_{i}"): f"kp{i}" for i in range(10)})
    for key in ("ESCAPE", "SPACE", "TAB", "ENTER", "BACKSPACE", "DELETE", "INSERT", "LEFT", "RIGHT",
                "UP", "DOWN", "PAGE_UP", "PAGE_DOWN", "HOME", "END", "MINUS", "EQUAL", "COMMA",
                "PERIOD", "SLASH", "SEMICOLON", "APOSTROPHE", "LEFT_BRACKET", "RIGHT_BRACKET",
                "BACKSLASH", "GRAVE_ACCENT", "LEFT_SHIFT", "RIGHT_SHIFT", "LEFT_CONTROL",
                "RIGHT_CONTROL", "LEFT_ALT", "RIGHT_ALT", "LEFT_SUPER", "RIGHT_SUPER", "KP_ENTER",
                "KP_ADD", "KP_SUBTRACT", "PRINT_SCREEN", "PAUSE"):
        names[getattr(glfw, f"KEY_{key}")] = key.lower()
    return names


KEY_NAMES = _key_names()
BUTTON_NAMES = {glfw.MOUSE_BUTTON_LEFT: "left", glfw.MOUSE_BUTTON_RIGHT: "right",
                glfw.MOUSE_BUTTON_MIDDLE: "middle"}
ACTION_NAMES = {glfw.PRESS: "press", glfw.RELEASE: "release", glfw.REPEAT: "repeat"}


def _mods(bits: int) -> frozenset:
    return frozenset(name for flag, name in ((glfw.MOD_SHIFT, "shift"), (glfw.MOD_CONTROL, "ctrl"),
                                             (glfw.MOD_ALT, "alt"), (glfw.MOD_SUPER, "super"))
                     if bits & flag)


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
        self._windowed: tuple[int, int, int, int] | None = None
        self._callbacks: list = []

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

    # -- input, cursor and fullscreen for the live app -----------------------------------------

    @property
    def window_size(self) -> tuple[int, int]:
        """Size in screen coordinates (what cursor positions are measured in)."""
        width, height = glfw.get_window_size(self.handle)
        return int(width), int(height)

    def set_input_handler(self, handler: Callable[[WindowInput], None]) -> None:
        """Call ``handler(WindowInput)`` for every key, character, mouse and resize happening.

        Called from ``poll_events`` on the thread that polls; unknown keys are passed with an
        empty name (a GUI may still want the press).
        """
        def key(_w, code, _scancode, action, mods):
            handler(WindowInput("key", KEY_NAMES.get(code, ""), ACTION_NAMES.get(action, ""), _mods(mods)))

        def char(_w, codepoint):
            handler(WindowInput("char", char=int(codepoint)))

        def button(_w, code, action, mods):
            x, y = glfw.get_cursor_pos(self.handle)
            handler(WindowInput("button", BUTTON_NAMES.get(code, str(code)), ACTION_NAMES.get(action, ""),
                                _mods(mods), float(x), float(y)))

        def cursor(_w, x, y):
            handler(WindowInput("cursor", x=float(x), y=float(y)))

        def scroll(_w, dx, dy):
            handler(WindowInput("scroll", x=float(dx), y=float(dy)))

        def resize(_w, width, height):
            handler(WindowInput("resize", x=float(width), y=float(height)))

        def focus(_w, focused):
            handler(WindowInput("focus", x=1.0 if focused else 0.0))

        self._callbacks = [key, char, button, cursor, scroll, resize, focus]  # keep them alive
        glfw.set_key_callback(self.handle, key)
        glfw.set_char_callback(self.handle, char)
        glfw.set_mouse_button_callback(self.handle, button)
        glfw.set_cursor_pos_callback(self.handle, cursor)
        glfw.set_scroll_callback(self.handle, scroll)
        glfw.set_framebuffer_size_callback(self.handle, resize)
        glfw.set_window_focus_callback(self.handle, focus)

    @property
    def fullscreen(self) -> bool:
        return bool(glfw.get_window_monitor(self.handle))

    def set_fullscreen(self, on: bool, monitor: int = 0) -> None:
        """Go fullscreen on monitor ``monitor`` (0 the primary) at its current mode, or back to
        the window's earlier place and size. RenderUnavailable names the valid monitors."""
        if on == self.fullscreen:
            return
        if not on:
            x, y, width, height = self._windowed or (50, 50, 1280, 720)
            glfw.set_window_monitor(self.handle, None, x, y, width, height, 0)  # type: ignore[arg-type]  # glfw: None leaves fullscreen (glfwSetWindowMonitor docs)
            return
        monitors = glfw.get_monitors() or []
        if not 0 <= monitor < len(monitors):
            raise RenderUnavailable(f"no monitor {monitor}; this display has "
                                    f"{len(monitors)} (valid: 0..{max(0, len(monitors) - 1)})")
        x, y = glfw.get_window_pos(self.handle)
        self._windowed = (int(x), int(y), *self.window_size)
        mode = glfw.get_video_mode(monitors[monitor])
        glfw.set_window_monitor(self.handle, monitors[monitor], 0, 0, mode.size.width,
                                mode.size.height, mode.refresh_rate)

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
