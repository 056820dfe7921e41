"""App actions: one handler per action name, whoever fires it (a key, a controller, the panel).

The names are those of mapping files (``action = "record"``) and of ``keys.py``: ``neutral``,
``preset:<name>``, ``blink``, ``record``, ``screenshot``, ``overlay``, ``panel``, ``help``,
``fullscreen``, ``quit``, ``gaze``, ``camera``, ``learn``, the transport of a playing take
(``play``, ``seek:<seconds>``, ``goto:<seconds|start|end>``, ``loop``, ``speed:<x|faster|slower|reverse>``) and
``bank`` (the live app has no banks of mappings; it says so on screen). An action that cannot be done here (fullscreen
offscreen, play without a take) is a message on screen, never an exception.
"""

from __future__ import annotations

import time
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from puppeteer.errors import UserError

if TYPE_CHECKING:
    from puppeteer.app.blinker import BlinkSource
    from puppeteer.app.gaze import CursorGaze
    from puppeteer.app.messages import Messages
    from puppeteer.app.presets import PresetPlayer
    from puppeteer.app.recording import RecordControl
    from puppeteer.app.show import Show
    from puppeteer.face.controls import FaceState
    from puppeteer.pipeline.loop import FrameLoop
    from puppeteer.pipeline.types import Surface

QUIT_AGAIN = 1.5        # seconds within which a second quit press really quits


class ActionTarget(Protocol):
    """Everything an action touches, and nothing else: the running show's parts (``LiveApp``
    is one; mypy checks that it fits). Written out so that what a key or a controller can reach
    is read here rather than searched for in the app, and so that a test can hand the actions
    parts of its own."""

    messages: Messages
    presets: PresetPlayer
    state: FaceState
    blink: BlinkSource
    gaze: CursorGaze
    record: RecordControl
    loop: FrameLoop
    show: Show
    surface: Surface
    transport: Any                 # the playing take's Transport (takes.transport), or None
    selected: str | None
    overlay_visible: bool
    panel_visible: bool
    help_visible: bool

    def quit(self) -> None: ...

    def learn(self, target: str) -> None: ...


class Actions:
    def __init__(self, app: ActionTarget) -> None:
        self.app = app
        self._quit_pressed = -1e9
        self.count = 0

    def __call__(self, action: str, source: str = "key") -> None:
        name, _, arg = action.partition(":")
        handler = getattr(self, f"do_{name}", None)
        if handler is None:
            self.app.messages.say(f"unknown action {action!r}", "warning")
            return
        self.count += 1
        try:
            handler(arg, source)
        except UserError as exc:
            self.app.messages.say(str(exc), "warning", key=f"action:{name}")

    # -- the face --------------------------------------------------------------------------
    def do_neutral(self, arg: str, source: str) -> None:
        self.app.presets.neutral()

    def do_preset(self, arg: str, source: str) -> None:
        self.app.presets.levels_of(arg, self.app.state.space)    # UserError for an unknown name
        self.app.presets.recall(arg)
        self.app.messages.say(f"preset {arg}", key="preset", ttl=1.5)

    def do_blink(self, arg: str, source: str) -> None:
        """``blink`` blinks; ``blink:on``, ``blink:off``, ``blink:toggle`` switch automatic blinking."""
        blink = self.app.blink
        if arg in ("", "trigger"):
            blink.trigger()
            return
        if arg not in ("on", "off", "toggle"):
            raise UserError(f"unknown blink action {arg!r}; valid: trigger, on, off, toggle")
        on = (not blink.automatic) if arg == "toggle" else arg == "on"
        if not blink.set_auto(on):
            self.app.messages.say("automatic blinking is not available in this build", "warning", key="blink")
            return
        self.app.messages.say(f"automatic blinking {'on' if on else 'off'}", key="blink", ttl=2.0)

    def do_gaze(self, arg: str, source: str) -> None:
        on = self.app.gaze.toggle()
        if self.app.gaze.eyes is None:
            self.app.messages.say("this head has no eyes to aim", "warning", key="gaze")
        else:
            self.app.messages.say(f"gaze follows the cursor: {'on' if on else 'off'}", key="gaze", ttl=2.0)

    # -- takes -----------------------------------------------------------------------------
    def do_record(self, arg: str, source: str) -> None:
        self.app.record.toggle()

    def _transport(self, name: str, arg: str) -> None:
        """The transport commands of a playing take (``takes.transport.command``)."""
        transport = self.app.transport
        if transport is None:
            self.app.messages.say("no take is playing (puppeteer play TAKE, or a show's [take])",
                                  key="transport", ttl=2.0)
            return
        from puppeteer.takes.transport import command  # noqa: PLC0415 - the transport commands only when a take is played
        line = command(transport, name, arg, self.app.loop.time)
        self.app.messages.say(f"take {line}", key="transport", ttl=1.5)

    def do_play(self, arg: str, source: str) -> None:
        self._transport("play", arg)

    def do_seek(self, arg: str, source: str) -> None:
        self._transport("seek", arg)

    def do_goto(self, arg: str, source: str) -> None:
        self._transport("goto", arg)

    def do_loop(self, arg: str, source: str) -> None:
        self._transport("loop", arg)

    def do_speed(self, arg: str, source: str) -> None:
        self._transport("speed", arg)

    # -- the window ------------------------------------------------------------------------
    def do_screenshot(self, arg: str, source: str) -> None:
        folder = Path(self.app.show.screenshot_folder)
        stamp = datetime.now().strftime("%Y%m%d-%H%M%S-%f")[:-3]
        path = folder / f"puppeteer-{stamp}.png"

        def done(p, error) -> None:
            if error is None:
                self.app.messages.say(f"screenshot saved {p}", key="screenshot")
            else:
                self.app.messages.say(f"screenshot failed: {error}", "error", key="screenshot")
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            self.app.messages.say(f"screenshot failed: {exc}", "error", key="screenshot")
            return
        self.app.loop.request_screenshot(path, done)

    def do_overlay(self, arg: str, source: str) -> None:
        self.app.overlay_visible = not self.app.overlay_visible

    def do_panel(self, arg: str, source: str) -> None:
        self.app.panel_visible = not self.app.panel_visible

    def do_help(self, arg: str, source: str) -> None:
        self.app.help_visible = not self.app.help_visible

    def do_fullscreen(self, arg: str, source: str) -> None:
        surface = self.app.surface
        surface.set_fullscreen(not surface.fullscreen)

    def do_camera(self, arg: str, source: str) -> None:
        self.app.loop.reset_camera()

    def do_quit(self, arg: str, source: str) -> None:
        now = time.monotonic()
        if source != "key" or now - self._quit_pressed <= QUIT_AGAIN:
            self.app.quit()
            return
        self._quit_pressed = now
        self.app.messages.say("press again to quit", "warning", key="quit", ttl=QUIT_AGAIN)

    def do_learn(self, arg: str, source: str) -> None:
        target = arg or self.app.selected
        if target is None:
            self.app.panel_visible = True
            self.app.messages.say("learn: pick a slider's learn button in the panel", key="learn", ttl=3.0)
            return
        self.app.learn(target)

    def do_bank(self, arg: str, source: str) -> None:
        self.app.messages.say("the live app has no mapping banks; 'bank' does nothing here",
                              key="bank", ttl=2.0)

    def do_none(self, arg: str, source: str) -> None:
        pass
