"""``LiveApp``: the live performance put together: a show, its devices and mappings, the frame
loop, the overlay and panel, keys, hot reload and recording.

What each part does lives in its own module; this one only wires them and owns the few
decisions that span them:

- the show file and every mapping file are watched; an edited file is read and validated on a
  thread of its own (``reload.BackgroundLoader``) and applied between two frames, so a reload
  never costs a frame; a broken file keeps the running configuration and says why on screen
  until it is fixed;
- the MIDI learn file: the show's ``[learn] mapping``, else its only mapping file when that is
  the show's own (never a shipped default), else ``learned.toml`` beside the show (without a
  show: ``~/.config/puppeteer/learned.toml``);
- the GUI is not even started while overlay, panel and help are all hidden, so a clean stream
  output costs nothing for it.

- a take can play underneath live input (``play_take``; the show's ``[take]`` at start and on
  reload): its ``TakePlayer`` is the first state source, its ``Transport`` (``app.transport``)
  runs on the loop's clock ``app.loop.time`` and the keys, the panel and controller actions drive it.

``puppeteer play`` is this app with a take and no devices (``puppeteer.app.playback``), on a
``FixedClock`` offscreen; the take recorder (``puppeteer.takes.live``) is given to it, and
plugs into the loop through ``puppeteer.app.recording``.
"""

from __future__ import annotations

import gc
import logging
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from puppeteer import resources
from puppeteer.app.actions import Actions
from puppeteer.app.blinker import BlinkSource, face_blinker
from puppeteer.pipeline.clock import WallClock
from puppeteer.app.devices import DeviceSet
from puppeteer.app.gaze import CursorGaze
from puppeteer.app.input import InputRouter
from puppeteer.app.keys import KeyMap
from puppeteer.pipeline.loop import FrameLoop
from puppeteer.app.messages import Messages
from puppeteer.app.presets import PresetPlayer
from puppeteer.app.recording import RecordControl
from puppeteer.app.reload import BackgroundLoader, FileWatcher
from puppeteer.app.show import Show, load_show
from puppeteer.app.stats import LatencyStats
from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import EventQueue
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.loader import holds_anything
from puppeteer.mapping.space import mapping_space
from puppeteer.render.antialias import from_samples
from puppeteer.render.scale import AUTO, DynamicScale
from puppeteer.takes.live import LiveRecorder

if TYPE_CHECKING:
    from puppeteer.app.gui.context import Gui
    from puppeteer.mapping.learn import Learner

log = logging.getLogger(__name__)


def learn_file(show: Show) -> Path:
    if show.learn_mapping is not None:
        return show.learn_mapping
    if show.path is None:
        return Path.home() / ".config" / "puppeteer" / "learned.toml"
    shipped = resources.folder("configs").resolve()
    own = [p for p in show.mapping_files() if shipped not in p.resolve().parents]
    if len(show.mapping_files()) == 1 and own:
        return own[0]
    return show.path.parent / "learned.toml"


def freeze_startup_objects() -> None:
    """Keep the garbage collector off everything built before the show starts.

    The rig, the meshes, the configs and the imported modules are hundreds of thousands of
    objects that live as long as the app; a full collection walks all of them and stops every
    Python thread meanwhile, the render thread included (a quarter of a second measured in a
    soak on two cores). ``gc.freeze`` moves them out of the collector's sight, so collections
    only look at what the show allocates. Called once, before the first frame.
    """
    if gc.get_freeze_count() == 0:
        gc.collect()
        gc.freeze()


def render_scale(scale: float | str, fps: float | None):
    """The loop's render scale for a show's ``scale``: a number as is; "auto": a DynamicScale
    holding 60 fps, or the show's ``fps`` when that is lower (an unpaced ``--fps 1000``
    measurement must not drive the scale to its floor)."""
    if scale == AUTO:
        return DynamicScale(min(fps or 60.0, 60.0))
    return float(scale)


class LiveApp:
    """A running show. ``run(frames)`` performs; ``close()`` releases everything.

    Args:
        show: the validated show (``load_show`` or the auto-detected one).
        surface: WindowSurface or OffscreenSurface.
        clock: defaults to a WallClock paced to ``show.fps`` offscreen (vsync paces windows).
        rig: defaults to the default head's rig.
        samples: MSAA samples (default: the show's antialiasing mode, ``Show.antialias``).
        messages: the overlay's messages (default: new ones).
        recorder: the take recorder's factory, ``recorder(space, rig, show, mapping, messages)``
            (default ``LiveRecorder``; None: the record key says recording is unavailable).
    """

    def __init__(self, show: Show, surface, clock=None, rig=None, samples: int | None = None,
                 messages: Messages | None = None, recorder: Callable | None = LiveRecorder,
                 backdrop=None) -> None:
        from puppeteer.face.rig import default_rig
        self.show = show
        self.surface = surface
        self.messages = messages or Messages()
        self.rig = rig or default_rig(0)
        self.state = FaceState(mapping_space())
        self.queue = EventQueue()
        self.engine = MappingEngine(self.state)
        self.learn_path = learn_file(show)
        files = self.mapping_files(show)
        if files:
            self.engine.load(*files)          # at start a bad mapping is the user's error: exit 2
        self.clock = clock or WallClock(None if surface.is_window else show.fps)
        self.stats = LatencyStats()
        aa = show.antialias if samples is None else from_samples(samples)
        self.loop = FrameLoop(surface, self.rig, self.state, self.engine, self.queue, self.clock,
                              aa.samples, show.view, self.stats, fxaa=aa.fxaa,
                              scale=render_scale(show.scale, show.fps), backdrop=backdrop)
        self.loop.on_error = lambda where, exc: self.messages.say(f"{where}: {exc}", "error", key=where)
        self.devices = DeviceSet(self.queue, self.engine, self.messages)
        self.presets = PresetPlayer(show.presets, show.preset_ease)
        self.blink = BlinkSource(face_blinker(show.blink_seed, show.auto_blink, self.clock.now), self.clock)
        self.gaze = CursorGaze(self.loop.eyes, show.follow_cursor)
        self.loop.sources += [self.presets, self.blink, self.gaze]
        self.record = RecordControl(None if recorder is None else lambda: recorder(
            self.state.space, self.rig, self.show, self.engine.mapping, self.messages), self.messages)
        self.loop.hooks.append(self.record)
        self.transport = None            # of the take playing underneath (play_take)
        self.player = None
        self.take_name = ""
        self.keys = KeyMap(show.keys, self.preset_names())
        self.act = Actions(self)
        self.selected: str | None = None
        self.overlay_visible, self.panel_visible, self.help_visible = show.overlay, show.panel, show.help
        self.gui: Gui | None = None
        self._shown = (False, False, False)
        self.learner: Learner | None = None
        self._quit = False
        self.watcher = FileWatcher(self.watched(show))
        self.loader = BackgroundLoader()
        self.reload_in_background = True    # False: load edited files on the frame thread (tests)
        from puppeteer.mapping.spec import ACTIONS
        for name in ACTIONS:
            self.engine.on_action(name, self._device_action(name))
        self.loop.before.append(self._between_frames)
        self.loop.layers.append(self._draw_gui)
        self.input = InputRouter(lambda: self.keys, self.act, self.gaze, self.loop,
                                 lambda: (self.gui, self.gui_visible))
        surface.set_input_handler(self.input)
        self.outputs: list = []
        self._use_outputs(self._open_outputs(show.outputs))   # a bad output at start: exit 2
        if show.take is not None:
            self._play_show_take(show.take)     # a bad take at start is the user's error: exit 2
        self.devices.open(show.devices)

    def _device_action(self, name: str):
        """The engine's callback for action ``name`` fired by a control: the app acts on it."""
        def fire(arg, event) -> None:
            self.act(f"{name}:{arg}" if arg else name, "device")
        return fire

    # -- configuration ---------------------------------------------------------------------
    def mapping_files(self, show: Show) -> tuple[Path, ...]:
        files = list(show.mapping_files())
        if self.learn_path not in files and holds_anything(self.learn_path):
            files.append(self.learn_path)
        return tuple(files)

    def watched(self, show: Show) -> list[Path]:
        return ([show.path] if show.path else []) + list(self.mapping_files(show)) + (
            [self.learn_path] if self.learn_path not in self.mapping_files(show) else [])

    def _between_frames(self) -> None:
        changed = self.watcher.changed()
        if changed:
            show_changed = self.show.path is not None and self.show.path in changed
            if not self.reload_in_background:
                self.reload_show() if show_changed else self.reload_mappings()
            elif show_changed:
                self.loader.submit("show", self._load_show)
            elif self.mapping_files(self.show):
                self.loader.submit("mappings", lambda files=self.mapping_files(self.show): self._load_mappings(files))
        done = self.loader.take()
        if done is not None:
            self._apply_loaded(*done)
        self.devices.check()
        self.gaze.camera = self.loop.camera
        self.gaze.size = self.surface.window_size

    # -- outputs: frame hooks sending the face elsewhere (VMC, OSC; puppeteer.bridge) ---------
    def _open_outputs(self, specs) -> list:
        from puppeteer.bridge.open import open_output
        opened: list = []
        try:
            for spec in specs:
                def say(text: str, level: str, key: str = f"output:{spec.url}") -> None:
                    self.messages.say(text, level, key=key, ttl=8.0)
                opened.append(open_output(spec, self.state.space, self.rig, say))
        except UserError:
            for hook in opened:
                hook.close()
            raise
        return opened

    def _use_outputs(self, hooks: list) -> None:
        """Replace the running outputs by ``hooks`` (between two frames)."""
        for old in self.outputs:
            if old in self.loop.hooks:
                self.loop.hooks.remove(old)
            old.close()
        self.outputs = list(hooks)
        self.loop.hooks.extend(self.outputs)

    # -- hot reload: load (any thread), then apply (between two frames) ----------------------
    def _load_show(self):
        """Read and validate the show file and the mappings it names (no side effects)."""
        assert self.show.path is not None, "only a show read from a file is reloaded"
        new = load_show(self.show.path, self.state.space)
        files = self.mapping_files(new)
        return new, (self._load_mappings(files) if files else None)

    def _load_mappings(self, files):
        from puppeteer.mapping.loader import load_mapping, merge
        return merge([load_mapping(p, self.state.space) for p in files])

    def _apply_loaded(self, name: str, value, error: Exception | None) -> None:
        if name == "show":
            if error is None:
                self._apply_show(*value)
            else:
                self._show_failed(error)
        elif error is None:
            self._apply_mappings(value)
        else:
            self._mappings_failed(error)

    def _show_failed(self, error: Exception) -> None:
        if not isinstance(error, UserError):
            log.error("show reload failed", exc_info=error)
        self.messages.say(f"{error}; keeping the previous show", "error", key="show", sticky=True)

    def _mappings_failed(self, error: Exception) -> None:
        if not isinstance(error, UserError):
            log.error("mapping reload failed", exc_info=error)
        self.messages.say(f"{error}; keeping the previous mapping", "error", key="mapping", sticky=True)

    def reload_show(self) -> bool:
        """Apply the edited show file now; on a mistake keep the running show and say why."""
        try:
            new, mapping = self._load_show()
        except UserError as exc:
            self._show_failed(exc)
            return False
        return self._apply_show(new, mapping)

    def _apply_show(self, new: Show, mapping) -> bool:
        try:
            # a changed [take] is opened here, between two frames (a take file is read once)
            take = self._open_show_take(new.take) if new.take != self.show.take and new.take else None
            outputs = self._open_outputs(new.outputs) if new.outputs != self.show.outputs else None
        except UserError as exc:
            self._show_failed(exc)
            return False
        try:
            self.devices.replace(new.devices)
        except UserError as exc:
            for hook in outputs or ():
                hook.close()
            self._show_failed(exc)
            return False
        old, self.show = self.show, new
        if outputs is not None:
            self._use_outputs(outputs)
        if mapping is not None:
            self.engine.use(mapping)
        self.messages.clear("show")
        self.messages.clear("mapping")
        if new.take != old.take:
            if take is not None and new.take is not None:
                player, transport = take
                self.play_take(player, transport, new.take.path.name)
            else:
                self.stop_take()
        self.presets.presets, self.presets.ease = dict(new.presets), new.preset_ease
        self.keys = KeyMap(new.keys, self.preset_names())
        for attr, field in (("overlay_visible", "overlay"), ("panel_visible", "panel"), ("help_visible", "help")):
            if getattr(old, field) != getattr(new, field):
                setattr(self, attr, getattr(new, field))
        if old.follow_cursor != new.follow_cursor:
            self.gaze.enabled = new.follow_cursor and self.gaze.eyes is not None
        self.learn_path = learn_file(new)
        if self.learner is not None:
            self.learner.path = self.learn_path
        self.watcher.watch(self.watched(new))
        self.messages.say(f"show reloaded: {new.title}", key="reload", ttl=2.0)
        return True

    def reload_mappings(self) -> bool:
        """Load and apply the mapping files now; on a mistake keep the running mapping."""
        files = self.mapping_files(self.show)
        if not files:
            return True
        try:
            mapping = self._load_mappings(files)
        except UserError as exc:
            self._mappings_failed(exc)
            return False
        return self._apply_mappings(mapping)

    def _apply_mappings(self, mapping) -> bool:
        self.engine.use(mapping)
        self.messages.clear("mapping")
        self.messages.say("mapping reloaded", key="reload", ttl=2.0)
        return True

    def preset_names(self) -> list[str]:
        """The show's presets; a show without any gets one per expression (keys 1..9)."""
        return self.presets.names() or list(self.state.space.expressions)

    # -- a take underneath live input ------------------------------------------------------
    def play_take(self, player, transport, name: str = "take") -> None:
        """Play ``player`` (a TakePlayer, a state source) under live input, driven by
        ``transport``; it replaces the take playing before, if any."""
        self.stop_take()
        self.loop.sources.insert(0, player)
        self.player, self.transport, self.take_name = player, transport, name

    def stop_take(self) -> None:
        if self.player is not None:
            if self.player in self.loop.sources:
                self.loop.sources.remove(self.player)
            self.player.withdraw(self.state)      # its values leave the face; live ones stay
            self.player.close()
        self.player, self.transport, self.take_name = None, None, ""

    @staticmethod
    def _open_show_take(spec):
        from puppeteer.takes.overdub import show_take
        return show_take(spec)

    def _play_show_take(self, spec) -> None:
        player, transport = self._open_show_take(spec)
        self.play_take(player, transport, spec.path.name)

    # -- the panel's side ------------------------------------------------------------------
    def set_from_panel(self, target: str, value: float) -> None:
        self.state.set(target, value)
        self.selected = target

    def _learner(self):
        if self.learner is None:
            from puppeteer.mapping.learn import Learner
            self.learner = Learner(self.engine, self.learn_path)
            self.learner.on_learned(self._learned)
        return self.learner

    def learn(self, target: str) -> None:
        learner = self._learner()
        learner.arm(target)
        self.selected = target
        self.messages.say(f"learn: move a control for {target}", "warning", key="learn", sticky=True)

    def cancel_learn(self) -> None:
        if self.learner is not None:
            self.learner.cancel()
        self.messages.clear("learn")

    def _learned(self, learned) -> None:
        self.messages.say(f"learned {learned.device} {learned.control} -> {learned.target or learned.action} "
                          f"({learned.path.name})", key="learn")
        self.watcher.watch(self.watched(self.show))
        self.watcher.touch(learned.path)

    # -- GUI ---------------------------------------------------------------------------------
    @property
    def gui_visible(self) -> bool:
        return self.overlay_visible or self.panel_visible or self.help_visible

    def _draw_gui(self, loop, dt: float) -> None:
        if self.learner is not None and self.learner.error:
            self.messages.say(f"learn failed: {self.learner.error}", "error", key="learn")
            self.learner.error = None
        shown = (self.overlay_visible, self.panel_visible, self.help_visible)
        newly_shown = any(now and not before for now, before in zip(shown, self._shown))
        self._shown = shown
        if not any(shown):
            return
        if self.gui is None:
            from puppeteer.app.gui.context import Gui
            self.gui = Gui(self.surface.ctx, scale=max(1.0, self.surface.window_size[1] / 900.0))
        self.gui.draw(self._build_gui, dt, self.surface.window_size, self.surface.fbo, layout_pass=newly_shown)

    def _build_gui(self) -> None:
        from puppeteer.app.gui.overlay import draw_help, draw_overlay
        from puppeteer.app.gui.panel import draw_panel
        if self.overlay_visible:
            draw_overlay(self)
        if self.panel_visible:
            draw_panel(self)
        if self.help_visible:
            draw_help(self)

    # -- running -----------------------------------------------------------------------------
    def quit(self) -> None:
        self._quit = True

    def run(self, frames: int | None = None, screenshot: Path | None = None) -> int:
        """Perform until quit, the window closes, or ``frames`` frames ran (the last one then
        written to ``screenshot``). Returns the number of frames drawn."""
        freeze_startup_objects()
        if frames is None:
            return self.loop.run(None, lambda: self._quit)
        ran = self.loop.run(max(0, frames - 1), lambda: self._quit)
        if ran == frames - 1 and not self._quit and not self.surface.should_close:
            if screenshot is not None:
                self.loop.request_screenshot(screenshot)
            self.loop.step()
            ran += 1
        return ran

    def close(self) -> None:
        self.loader.wait(2.0)              # a reload still reading files: let it end first
        self.devices.close()
        self.loop.close()
        if self.gui is not None:
            self.gui.release()
            self.gui = None
