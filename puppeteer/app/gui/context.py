"""The live app's Dear ImGui (imgui-bundle) context: font, style, input and one frame of GUI.

Why imgui-bundle: it is maintained (Dear ImGui 1.92, wheels for Linux, macOS and Windows on
PyPI, no compiler needed), immediate mode suits a loop that redraws anyway, and the sliders,
buttons and tables of the panel come for free. It needs no window toolkit of its own: the
window's ``WindowInput`` records are translated here into ImGui's input events, and
``ImguiRenderer`` draws with moderngl, so the GUI works in the window and offscreen alike.

Text is set in Roboto (shipped inside imgui-bundle) at 17 px scaled with the window height, so
it stays legible on a 1080p stage monitor and in a 720p stream.
"""

from __future__ import annotations

import os

import imgui_bundle
from imgui_bundle import imgui

from puppeteer.app.gui.renderer import ImguiRenderer

FONT = os.path.join(os.path.dirname(imgui_bundle.__file__), "assets", "fonts", "Roboto", "Roboto-Regular.ttf")
FONT_PX = 17.0

_KEYS = {
    "tab": "tab", "left": "left_arrow", "right": "right_arrow", "up": "up_arrow", "down": "down_arrow",
    "page_up": "page_up", "page_down": "page_down", "home": "home", "end": "end", "insert": "insert",
    "delete": "delete", "backspace": "backspace", "space": "space", "enter": "enter",
    "escape": "escape", "kp_enter": "keypad_enter", "minus": "minus", "period": "period",
    "comma": "comma", "left_shift": "left_shift", "right_shift": "right_shift",
    "left_control": "left_ctrl", "right_control": "right_ctrl", "left_alt": "left_alt",
    "right_alt": "right_alt",
}
_MODS = {"left_shift": "mod_shift", "right_shift": "mod_shift", "left_control": "mod_ctrl",
         "right_control": "mod_ctrl", "left_alt": "mod_alt", "right_alt": "mod_alt"}
_BUTTONS = {"left": 0, "right": 1, "middle": 2}


def _imgui_key(name: str):
    if len(name) == 1 and name.isalpha():
        return getattr(imgui.Key, name)
    if len(name) == 1 and name.isdigit():
        return getattr(imgui.Key, f"_{name}")
    if name.startswith("f") and name[1:].isdigit():
        return getattr(imgui.Key, name)
    mapped = _KEYS.get(name)
    return getattr(imgui.Key, mapped) if mapped else None


class Gui:
    """One ImGui context with its renderer; ``frame()`` brackets the widget calls of a frame."""

    def __init__(self, ctx, scale: float = 1.0) -> None:
        self.context = imgui.create_context()
        imgui.set_current_context(self.context)
        io = imgui.get_io()
        io.set_ini_filename("")                  # no imgui.ini in the performer's folder
        self.font = io.fonts.add_font_from_file_ttf(FONT, FONT_PX) if os.path.exists(FONT) else None
        imgui.style_colors_dark()
        style = imgui.get_style()
        style.window_rounding = 4.0
        style.frame_rounding = 3.0
        style.window_border_size = 0.0
        self.scale = scale
        self.renderer = ImguiRenderer(ctx)
        self._mouse = (-1.0, -1.0)

    # -- input -----------------------------------------------------------------------------
    def feed(self, event) -> None:
        """Pass one WindowInput to ImGui."""
        imgui.set_current_context(self.context)
        io = imgui.get_io()
        kind = event.kind
        if kind == "cursor":
            self._mouse = (event.x, event.y)
            io.add_mouse_pos_event(event.x, event.y)
        elif kind == "button" and event.name in _BUTTONS and event.action in ("press", "release"):
            io.add_mouse_pos_event(event.x, event.y)
            io.add_mouse_button_event(_BUTTONS[event.name], event.action == "press")
        elif kind == "scroll":
            io.add_mouse_wheel_event(event.x, event.y)
        elif kind == "char":
            if 0 < event.char < 0x10000:
                io.add_input_character(event.char)
        elif kind == "key":
            key = _imgui_key(event.name)
            if key is None:
                return
            down = event.action != "release"
            io.add_key_event(key, down)
            if event.name in _MODS:
                io.add_key_event(getattr(imgui.Key, _MODS[event.name]), down)
        elif kind == "focus":
            io.add_focus_event(bool(event.x))

    @property
    def wants_mouse(self) -> bool:
        """The pointer is over a GUI window (clicks and drags are the GUI's, not the camera's)."""
        imgui.set_current_context(self.context)
        return bool(imgui.get_io().want_capture_mouse)

    @property
    def wants_keyboard(self) -> bool:
        """A text field has the keyboard (typing a value must not fire app keys)."""
        imgui.set_current_context(self.context)
        return bool(imgui.get_io().want_text_input)

    # -- one frame -------------------------------------------------------------------------
    def draw(self, build, dt: float, window_size: tuple[int, int], fbo, layout_pass: bool = False) -> None:
        """Run ``build()`` (the widget calls) as one ImGui frame and draw it over ``fbo``.

        ImGui sizes an auto-resizing window on the frame it first appears and shows it from the
        next one; ``layout_pass`` runs one undrawn frame first, so a window that has just been
        switched on is in the very frame that follows (a one-frame screenshot has its overlay).
        """
        imgui.set_current_context(self.context)
        io = imgui.get_io()
        io.display_size = imgui.ImVec2(float(window_size[0]), float(window_size[1]))
        fb_w, fb_h = fbo.size
        io.display_framebuffer_scale = imgui.ImVec2(fb_w / max(1, window_size[0]), fb_h / max(1, window_size[1]))
        for passes_left in ((1, 0) if layout_pass else (0,)):
            io.delta_time = dt if dt > 0 and not passes_left else 1e-3
            imgui.new_frame()
            if self.font is not None:
                imgui.push_font(self.font, FONT_PX * self.scale)
            try:
                build()
            finally:
                if self.font is not None:
                    imgui.pop_font()
                imgui.render()
        self.renderer.render(imgui.get_draw_data(), fbo)

    def release(self) -> None:
        imgui.set_current_context(self.context)
        self.renderer.release()
        imgui.destroy_context(self.context)
