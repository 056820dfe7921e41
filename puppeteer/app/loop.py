"""The frame loop: drain events -> mappings -> state sources -> solve -> draw -> layers -> present
-> hooks, once per frame, on one thread, never waiting on a device.

Everything that differs between performing live, playing a take in the window and exporting a
video is plugged in: the *clock* (wall clock, or a fixed step), the *surface* (window or
offscreen), the *state sources* (presets, blink, cursor gaze, a take playing underneath live
input), the *layers* drawn over the face before it is shown (the overlay and panel), and the
*hooks* that see each finished frame (latency statistics, the take recorder, a video writer).
Input adapters run on their own threads and only ever put events on the queue; the loop drains
it at the start of a frame, so every event drained for frame k is visible in frame k.

Work is skipped when it would repeat the last frame's: the solver (vertices, normals, wrinkle
facets, the jaw's rigid teeth) and the upload run only when a control level changed after the
expression layer, the gaze pose only when the gaze did. The head pose controls turn the view
(``render/head_pose.py``), as in playback and export. The vertex array the solver fills is
allocated once.
"""

from __future__ import annotations

import logging
import time
from typing import Callable

import numpy as np

from puppeteer.app.camera import LiveCamera
from puppeteer.pipeline.types import Clock, Engine, Frame, FrameHook, StateSource, Surface
from puppeteer.face.controls import FaceState
from puppeteer.face.eyes import GazePose
from puppeteer.inputs.events import EventQueue
from puppeteer.render.camera import Camera
from puppeteer.render.frame import FrameRenderer
from puppeteer.render.head_pose import head_camera
from puppeteer.render.offscreen import portrait_points
from puppeteer.render.scene import FaceScene

log = logging.getLogger(__name__)

Layer = Callable[["FrameLoop", float], None]     # (loop, seconds since the previous frame)


def default_camera(mesh, size: tuple[int, int], view: str = "front") -> Camera:
    """The camera the live app starts with (and returns to on 'reset camera')."""
    return LiveCamera.preset(view, portrait_points(mesh), aspect=size[0] / max(1, size[1]))


class FrameLoop:
    """Owns the per-frame order; see the module docstring for what plugs in where.

    Args:
        surface: WindowSurface or OffscreenSurface (``ctx``, ``fbo``, ``size``, ``present``).
        rig: the FaceRig solved each frame.
        state: the FaceState mappings, sources and the panel write.
        engine: the MappingEngine (``step(events, now)``), or None for no live input.
        queue: the EventQueue the input sources fill.
        clock: WallClock (live) or FixedClock (export, deterministic playback).
        samples: MSAA samples for the face (0: none).
        fxaa: FXAA over the face after drawing (``render/fxaa.py``; the live default with 0 samples).
        scale: the face's render scale (``render/scale.py``): a number in 0.25..1, or a
            DynamicScale that picks it from the frame times (the overlay and panel stay sharp).
        view: the starting camera view.
        stats: a LatencyStats to receive per-phase times (it is also added as a hook).
    """

    def __init__(self, surface: Surface, rig, state: FaceState, engine: Engine | None, queue: EventQueue,
                 clock: Clock, samples: int = 4, view: str = "front", stats=None, fxaa: bool = False,
                 scale=1.0) -> None:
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
        self.errors: dict[str, int] = {}
        self.on_error: Callable[[str, Exception], None] | None = None
        self.stats = stats
        if stats is not None:
            self.hooks.append(stats)
        self.scene = FaceScene(surface.ctx, rig.mesh)
        self.eyes = self.scene.eyes
        self.frames = FrameRenderer(surface.ctx, surface.size, samples, fxaa=fxaa, scale=scale)
        self.camera = default_camera(rig.mesh, surface.size, view)
        self.index = 0
        self.time = 0.0
        self._vertices = np.empty((rig.mesh.n_vertices, 3), dtype=np.float64)
        self._levels: np.ndarray | None = None
        self._gaze: tuple[float, float] | None = None
        self._pose: GazePose | None = None
        self._gaze_idx = tuple(state.space.index.get(n) for n in ("gaze_x", "gaze_y"))
        self._head_idx = tuple(state.space.index.get(n) for n in ("head_yaw", "head_pitch"))
        self._screenshot: list = []
        self._last_swap: float | None = None
        self._phase = time.perf_counter
        self.solves = 0
        self.last_rect: tuple[int, int, int, int] | None = None     # the multisampled rectangle of the last frame
        self.started = False

    # -- plumbing for the app, playback and tests --------------------------------------------
    def request_screenshot(self, path, done: Callable | None = None) -> None:
        """Write the next frame (with its layers, as shown) to ``path`` as PNG."""
        self._screenshot.append((path, done))

    def reset_camera(self) -> None:
        self.camera = default_camera(self.rig.mesh, self.surface.size, self.view)

    def _resize(self) -> None:
        size = self.surface.size
        if size == self.frames.size or size[0] < 1 or size[1] < 1:
            return
        scale = self.frames.scale
        self.frames.release()
        self.frames = FrameRenderer(self.surface.ctx, size, self.samples, fxaa=self.fxaa, scale=scale)
        self.camera.aspect = size[0] / size[1]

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
        t = self.clock.tick()
        dt = t - self.time if self.index else 0.0
        self.time = t
        tb = phase()
        self.surface.poll()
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
        self._solve()
        t2 = phase()
        rect = self.frames.render(self.scene, self._view(), self._gaze_pose(), dst=self.surface.fbo)
        t3 = phase()
        for layer in self.layers:
            self._guard(f"layer {getattr(layer, '__name__', type(layer).__name__)}", layer, self, dt)
        t4 = phase()
        if self._screenshot:
            self._write_screenshots()
        presenting = time.monotonic()
        self.surface.present()
        swap = time.monotonic()
        t5 = phase()
        frame = Frame(self.index, t, self.state, events, swap, drained, presenting)
        if self.resolution is not None:
            self.frames.set_scale(self.resolution.observe(swap))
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

    def _solve(self) -> None:
        # The rig's levels are the face state after the expression layer (emotions and action
        # units resolved into control levels): equal levels are an equal face.
        levels = self.rig.levels(self.state)
        if self._levels is not None and np.array_equal(levels, self._levels):
            return
        self._levels = levels
        posed = self.rig.frame(levels, out=self._vertices)
        self.scene.update(posed.vertices, posed.normals, posed.facets, rigid=self.rig.rigid(levels))
        self.solves += 1

    def _view(self):
        """The camera as drawn: the user's (orbit, zoom) turned against the head pose controls."""
        iy, ip = self._head_idx
        levels = self.state.levels
        return head_camera(self.camera, float(levels[iy]) if iy is not None else 0.0,
                           float(levels[ip]) if ip is not None else 0.0)

    def _gaze_pose(self):
        if self.eyes is None:
            return None
        ix, iy = self._gaze_idx
        gaze = (self.state.levels[ix] if ix is not None else 0.0,
                self.state.levels[iy] if iy is not None else 0.0)
        if gaze != self._gaze:
            self._gaze = gaze
            self._pose = self.eyes.gaze_rotations(*gaze)
        return self._pose

    def _write_screenshots(self) -> None:
        from puppeteer.app.surface import read_image  # noqa: PLC0415 - image writing only when a screenshot is asked for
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
            if self.surface.should_close or (should_stop is not None and should_stop()):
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
        self.frames.release()
        self.scene.release()
