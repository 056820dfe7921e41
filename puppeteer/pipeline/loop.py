"""The frame loop: drain events -> mappings -> state sources -> pose -> draw -> layers -> present
-> hooks, once per frame, on one thread, never waiting on a device.

Everything that differs between performing live, playing a take, exporting a video and
recording without a picture is plugged in: the *clock* (wall clock, or a fixed step), the
*surface* (window, offscreen, or none at all for ``record``), the *state sources* (presets,
blink, cursor gaze, a take playing underneath live input), the *layers* drawn over the face
before it is shown (the overlay and panel), and the *hooks* that see each finished frame
(latency statistics, the take recorder, a video writer). Input adapters run on their own
threads and only ever put events on the queue; the loop drains it at the start of a frame, so
every event drained for frame k is visible in frame k.

The face is posed and drawn by the frame composer (``pipeline/compose.py``), the one path from a
face state to a picture: the solver runs only when a control level changed after the
expression layer, the upload only for a newly posed face, the gaze pose only when the gaze
moved; the head pose controls turn the view. ``before_draw`` callbacks run between the pose and
the draw: a pipelined readback (``pipeline/readback.py``) reads the previous frame's pixels
there, after the rasterizer finished them while this frame was solved.
"""

from __future__ import annotations

import logging
import time
from typing import Callable

from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import EventQueue
from puppeteer.pipeline.camera import default_camera
from puppeteer.pipeline.compose import FaceDrawer, Poser, PosedFace
from puppeteer.pipeline.frame import Frame, FrameHook, StateSource
from puppeteer.pipeline.types import Clock, Engine, Surface
from puppeteer.render.camera import Camera

log = logging.getLogger(__name__)

Layer = Callable[["FrameLoop", float], None]     # (loop, seconds since the previous frame)


class FrameLoop:
    """Owns the per-frame order; see the module docstring for what plugs in where.

    Args:
        surface: WindowSurface or OffscreenSurface (``ctx``, ``fbo``, ``size``, ``present``), or
            None: no picture (``record``), the loop runs input, mappings, sources and hooks.
        rig: the FaceRig posed each frame (None without a surface: nothing is posed).
        state: the FaceState mappings, sources and the panel write.
        engine: the MappingEngine (``step(events, now)``), or None for no live input.
        queue: the EventQueue the input sources fill.
        clock: WallClock (live, record) or FixedClock (export, deterministic playback).
        samples: MSAA samples for the face (0: none).
        fxaa: FXAA over the face after drawing (``render/fxaa.py``; the live default with 0 samples).
        scale: the face's render scale (``render/scale.py``): a number in 0.25..1, or a
            DynamicScale that picks it from the frame times (the overlay and panel stay sharp).
        view: the starting camera view.
        stats: a LatencyStats to receive per-phase times (it is also added as a hook).
        iris: iris colour name (configs/face/eyes.toml).
        backdrop: what is behind the face (``render/background.py``: studio, or a key colour).
        poser, drawer: a composer's halves to share (a renderer that also draws single states);
            by default the loop makes its own on ``surface.ctx`` and releases them on close.
    """

    def __init__(self, surface: Surface | None, rig, state: FaceState, engine: Engine | None, queue: EventQueue,
                 clock: Clock, samples: int = 4, view: str = "front", stats=None, fxaa: bool = False,
                 iris: str | None = None, poser: Poser | None = None,
                 drawer: FaceDrawer | None = None, scale=1.0, backdrop=None) -> None:
        self.surface = surface
        self.rig = rig
        self.state = state
        self.engine = engine
        self.queue = queue
        self.clock = clock
        self.view = view
        self.samples = samples
        self.fxaa = fxaa
        self.resolution = None if isinstance(scale, (int, float)) else scale   # a DynamicScale
        scale = scale.scale if self.resolution is not None else float(scale)
        self.sources: list[StateSource] = []
        self.hooks: list[FrameHook] = []
        self.layers: list[Layer] = []
        self.before: list[Callable[[], None]] = []      # after input polling: reloads, device checks
        self.before_draw: list[Callable[[], None]] = []  # posed, not drawn yet: pipelined readback
        self.errors: dict[str, int] = {}
        self.on_error: Callable[[str, Exception], None] | None = None
        self.stats = stats
        if stats is not None:
            self.hooks.append(stats)
        self.resolution = None if isinstance(scale, (int, float)) else scale   # a DynamicScale
        scale = scale.scale if self.resolution is not None else float(scale)
        drawing = surface is not None
        self.poser = poser or (Poser(rig) if drawing else None)
        self._own_drawer = drawer is None and drawing
        if surface is not None and drawer is None:
            drawer = FaceDrawer(surface.ctx, rig.mesh, surface.size, samples, fxaa=fxaa, iris=iris, scale=scale,
                                backdrop=backdrop)
        self.drawer = drawer
        self.eyes = drawer.eyes if drawer is not None else None
        self.camera: Camera | None = default_camera(rig.mesh, surface.size, view) if surface is not None else None
        self.posed: PosedFace | None = None
        self.index = 0
        self.time = 0.0
        self._screenshot: list = []
        self._phase = time.perf_counter
        self.last_rect: tuple[int, int, int, int] | None = None     # the multisampled rectangle of the last frame
        self.started = False

    @property
    def solves(self) -> int:
        """How many frames were solved (the others repeated the last frame's levels)."""
        return self.poser.solves if self.poser is not None else 0

    @property
    def frames(self):
        """The FrameRenderer the face is composed with (None without a surface)."""
        return self.drawer.frames if self.drawer is not None else None

    # -- plumbing for the app, playback and tests --------------------------------------------
    def request_screenshot(self, path, done: Callable | None = None) -> None:
        """Write the next frame (with its layers, as shown) to ``path`` as PNG."""
        self._screenshot.append((path, done))

    def reset_camera(self) -> None:
        if self.surface is not None:
            self.camera = default_camera(self.rig.mesh, self.surface.size, self.view)

    def _resize(self) -> None:
        surface, drawer, camera = self.surface, self.drawer, self.camera
        if surface is None or drawer is None or camera is None:
            return
        size = surface.size
        if size == drawer.size or size[0] < 1 or size[1] < 1:
            return
        drawer.resize(size)
        camera.aspect = size[0] / size[1]

    def _guard(self, where: str, fn, *args) -> None:
        try:
            fn(*args)
        except Exception as exc:    # a plug-in failing must not stop the show
            count = self.errors.get(where, 0) + 1
            self.errors[where] = count
            if count == 1:
                log.exception("%s failed", where)
            if self.on_error is not None:
                self.on_error(where, exc)

    # -- one frame ---------------------------------------------------------------------------
    def step(self) -> Frame:
        """Run one frame and return it (after the hooks saw it)."""
        if not self.started:
            self.clock.start()
            self.started = True
        phase = self._phase
        stats = self.stats
        surface = self.surface
        t = self.clock.tick()
        dt = t - self.time if self.index else 0.0
        self.time = t
        tb = phase()
        if surface is not None:
            surface.poll()
            self._resize()
        for fn in self.before:
            self._guard("frame callback", fn)
        t0 = phase()
        events = self.queue.drain()
        drained = time.monotonic()
        if self.engine is not None:
            self.engine.step(events, self.clock.now)
        for source in self.sources:
            self._guard(f"state source {type(source).__name__}", source.apply, t, self.state)
        t1 = phase()
        rect = None
        poser, drawer, camera = self.poser, self.drawer, self.camera
        posed = None
        if surface is not None and poser is not None:
            posed = self.posed = poser.pose(self.state)
            for fn in self.before_draw:
                fn()
        t2 = phase()
        if surface is not None and drawer is not None and posed is not None and camera is not None:
            rect = drawer.draw(posed, camera, dst=surface.fbo)
        t3 = phase()
        for layer in self.layers:
            self._guard(f"layer {getattr(layer, '__name__', type(layer).__name__)}", layer, self, dt)
        t4 = phase()
        if self._screenshot:
            self._write_screenshots()
        presenting = time.monotonic()
        if surface is not None:
            surface.present()
        # shown now; without a surface nothing is shown: the frame's moment is its clock's
        swap = time.monotonic() if surface is not None else self.clock.now
        t5 = phase()
        frame = Frame(self.index, t, self.state, events, swap, drained, presenting)
        if self.resolution is not None and self.drawer is not None:
            self.drawer.set_scale(self.resolution.observe(swap))
        for hook in self.hooks:
            self._guard(f"frame hook {type(hook).__name__}", hook.on_frame, frame)
        if stats is not None:
            stats.add_phase("callbacks", t0 - tb)
            stats.add_phase("input", t1 - t0)
            stats.add_phase("solve", t2 - t1)
            stats.add_phase("draw", t3 - t2)
            stats.add_phase("gui", t4 - t3)
            stats.add_phase("present", t5 - t4)
            stats.add_phase("hooks", phase() - t5)
        self.last_rect = rect
        self.index += 1
        return frame

    def _write_screenshots(self) -> None:
        from puppeteer.pipeline.surface import read_image  # noqa: PLC0415 - image writing only when a screenshot is asked for
        if self.surface is None:       # no picture to write (record): the requests are dropped
            self._screenshot = []
            return
        image = read_image(self.surface.fbo)
        requests, self._screenshot = self._screenshot, []
        for path, done in requests:
            try:
                image.save(path)
                ok: Exception | None = None
            except OSError as exc:
                ok = exc
            if done is not None:
                done(path, ok)
            elif ok is not None:
                raise ok

    def run(self, frames: int | None = None, should_stop: Callable[[], bool] | None = None) -> int:
        """Run frames until ``frames`` ran, the surface closes or ``should_stop()``; the count."""
        ran = 0
        while frames is None or ran < frames:
            if (self.surface is not None and self.surface.should_close) or (should_stop is not None and should_stop()):
                break
            self.step()
            ran += 1
        return ran

    def close(self) -> None:
        for obj in list(self.sources) + list(self.hooks):
            try:
                obj.close()
            except Exception:
                log.exception("closing %s failed", type(obj).__name__)
        if self._own_drawer and self.drawer is not None:
            self.drawer.release()
