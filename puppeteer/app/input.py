"""Window input for the live app: keys to actions, mouse to the camera, the GUI and the gaze.

Every WindowInput goes to the GUI first (so it can track the mouse and typing). A key press
then fires its bound action unless the GUI is taking text; a left drag that starts outside the
GUI's windows orbits the camera (the face turns with the hand), the wheel zooms, and the cursor
position feeds the cursor gaze.

The router is given the parts it uses, not the app: the action dispatcher, the cursor gaze, the
frame loop (whose camera the mouse turns) and two getters for what the app replaces while it
runs (the key map on a show reload, the GUI when it is first shown).
"""

from __future__ import annotations

from typing import Callable

ORBIT_DEG_PER_PIXEL = 0.3
ZOOM_PER_NOTCH = 1.1


class InputRouter:
    """Args:
        keys: () -> the KeyMap in use.
        act: the action dispatcher (``Actions``), ``act(action, source)``.
        gaze: the CursorGaze (``move(x, y)``).
        loop: the FrameLoop (its ``camera`` orbits and zooms).
        gui: () -> (the Gui or None, whether any of it is shown).
    """

    def __init__(self, keys: Callable, act: Callable[[str, str], None], gaze, loop, gui: Callable) -> None:
        self.keys, self.act, self.gaze, self.loop, self.gui = keys, act, gaze, loop, gui
        self._drag: tuple[float, float] | None = None

    def __call__(self, ev) -> None:
        made, visible = self.gui()
        gui = made if visible else None
        if made is not None:
            made.feed(ev)
        kind = ev.kind
        if kind == "key":
            if ev.action not in ("press", "repeat") or (gui is not None and gui.wants_keyboard):
                return
            action = self.keys().action_for(ev.name, ev.mods)
            if action is None or (ev.action == "repeat" and not action.startswith("seek")):
                return
            self.act(action, "key")
        elif kind == "button" and ev.name == "left":
            if ev.action == "press" and not (gui is not None and gui.wants_mouse):
                self._drag = (ev.x, ev.y)
            elif ev.action == "release":
                self._drag = None
        elif kind == "cursor":
            self.gaze.move(ev.x, ev.y)
            if self._drag is not None:
                dx, dy = ev.x - self._drag[0], ev.y - self._drag[1]
                self._drag = (ev.x, ev.y)
                self.loop.camera.orbit(-dx * ORBIT_DEG_PER_PIXEL, dy * ORBIT_DEG_PER_PIXEL)
        elif kind == "scroll":
            if not (gui is not None and gui.wants_mouse):
                self.loop.camera.zoom(ZOOM_PER_NOTCH ** ev.y)
        elif kind == "focus" and not ev.x:
            self._drag = None

    @property
    def dragging(self) -> bool:
        return self._drag is not None
