"""Render a take offscreen, frame by frame, the same way every time.

Frame ``i`` of an export at ``fps`` shows take time ``i / fps`` exactly (a fixed-step clock, not
the wall clock), sampled by the TakePlayer, solved by the rig (a pure function of the levels)
and drawn by the offscreen renderer into the same EGL context, so two renders of a take give the
same pixels (the determinism test compares their hashes). The head pose controls turn the
camera the other way round the head (yaw and pitch; roll is not drawn), so the face turns on
screen while the rig stays the rig; the gaze controls aim the eyes.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import math
from typing import Iterator

import numpy as np

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.render.antialias import EXPORT_DEFAULT, Antialias, antialias, from_samples
from puppeteer.render.camera import VIEWS
from puppeteer.render.head_pose import head_camera, head_levels
from puppeteer.takes.player import TakePlayer
from puppeteer.takes.take import Take


def flip(raw: bytes, size: tuple[int, int]) -> np.ndarray:
    """Bottom-up packed RGB bytes -> (height, width, 3) top row first."""
    return np.frombuffer(raw, np.uint8).reshape(size[1], size[0], 3)[::-1]


def _gl_flush():
    """glFlush: hands the queued draw calls to llvmpipe's threads now rather than at the read."""
    try:
        lib = ctypes.CDLL(ctypes.util.find_library("OpenGL") or "libOpenGL.so.0")
        return lib.glFlush
    except (OSError, AttributeError):   # no GLVND library: the read flushes, a little later
        return lambda: None


_flush = _gl_flush()


def choose_antialias(aa: str | None = None, samples: int | None = None) -> Antialias:
    """The mode named ``aa``, or the MSAA mode of ``samples``, or the export's default (not both)."""
    if aa is not None and samples is not None:
        raise UserError(f"give --aa {aa} or --samples {samples}, not both (--samples N is --aa msaaN)")
    if samples is not None:
        return from_samples(samples)
    return antialias(EXPORT_DEFAULT if aa is None else aa)


def frame_count(duration: float, fps: float) -> int:
    """Frames of an export at ``fps`` covering 0..duration (both ends)."""
    return int(math.floor(duration * fps + 1e-9)) + 1


class TakeRenderer:
    """Draws face states headless at ``size``; one EGL context for all frames.

    Args:
        size: (width, height) in pixels.
        view: camera preset (VIEWS) the head pose turns from.
        samples: MSAA samples, for an MSAA mode by count (4: ``msaa4``, as the live window; 0: none).
        lod: level of detail of the default head.
        rig: a FaceRig to draw instead (an imported face, ``--face RIGDIR``).
        aa: antialiasing mode by name (``render/antialias.py``); with neither this nor
            ``samples``, the export's default, ``fxaa``.
    """

    def __init__(self, size: tuple[int, int] = (1280, 720), view: str = "front", samples: int | None = None,
                 lod: int = 0, iris: str | None = None, rig=None, aa: str | None = None) -> None:
        from puppeteer.app.camera import LiveCamera  # noqa: PLC0415 - cameras and GL only when frames are rendered: CSV and MIDI export never load them
        from puppeteer.render.camera import Camera  # noqa: PLC0415 - cameras and GL only when frames are rendered
        from puppeteer.render.offscreen import OffscreenRenderer, portrait_points  # noqa: PLC0415 - cameras and GL only when frames are rendered
        if view not in VIEWS:
            Camera.preset(view, np.zeros((1, 3)))  # raises the UserError naming the views
        self.aa = choose_antialias(aa, samples)
        self.rig = rig if rig is not None else default_rig(lod)
        self.renderer = OffscreenRenderer(self.rig.mesh, size, self.aa.samples, iris, fxaa=self.aa.fxaa)
        self.size = self.renderer.size
        # the live loop's camera: its matrices are computed once per pose, not per draw call
        self.base = LiveCamera.preset(view, portrait_points(self.rig.mesh), aspect=self.size[0] / self.size[1])
        self._vertices = np.empty_like(self.rig.mesh.vertices)

    def camera(self, state: FaceState):
        return head_camera(self.base, *head_levels(state))

    # -- one frame in three steps: prepare (numpy), draw (GL commands), read (waits for GL) ------
    def _prepare(self, state: FaceState):
        """What the draw needs, all on the CPU: the solve as the live loop does it (wrinkle facets,
        the jaw's teeth), the camera and the gaze pose."""
        levels = self.rig.levels(state)
        posed = self.rig.frame(levels, out=self._vertices)
        gaze = self.renderer.pose((state.get("gaze_x"), state.get("gaze_y")))
        return posed, self.rig.rigid(levels), self.camera(state), gaze

    def _draw(self, prepared) -> None:
        posed, rigid, camera, gaze = prepared
        r = self.renderer
        r.scene.update(posed.vertices, posed.normals, posed.facets, rigid=rigid)
        r.frames.render(r.scene, camera, gaze)
        _flush()

    def _read(self, into: bytearray | None = None):
        target = self.renderer.frames.target.resolved
        if into is None:
            return target.read(components=3, alignment=1)
        target.read_into(into, components=3, alignment=1)
        return into

    def render_raw(self, state: FaceState) -> bytes:
        """One face state as packed RGB bytes, bottom row first (as GL reads them)."""
        self._draw(self._prepare(state))
        return self._read()

    def render(self, state: FaceState) -> np.ndarray:
        """(height, width, 3) uint8 RGB of one face state, top row first."""
        return flip(self.render_raw(state), self.size)

    def frames(self, take: Take, fps: float, start: float = 0.0, end: float | None = None,
               player: TakePlayer | None = None, raw: bool = False, pipelined: bool = True,
               buffers: int = 0) -> Iterator[tuple[int, float, np.ndarray]]:
        """(index, take time, pixels) for every export frame of ``take`` from ``start`` to ``end``
        (``raw``: the bottom-up bytes of ``render_raw`` instead of an array).

        ``pipelined``: frame i+1 is sampled and solved while llvmpipe's threads still draw frame
        i (its commands are flushed first, the read waits for them), so the solver's numpy work
        and the rasterizer overlap on two cores; the pixels are the same either way (the same
        states reach the same draw calls). ``buffers`` > 0: raw frames are read into that many
        reused bytearrays in turn, so a consumer must be done with a frame ``buffers`` frames
        later (the video writer's queue is sized for it); 0: a new bytes object per frame.
        """
        player = player or TakePlayer(take)
        end = take.duration if end is None else min(end, take.duration)
        origin = float(take.times[0])
        n = frame_count(max(0.0, end - start), fps)
        state = FaceState(take.space)
        ring = [bytearray(self.size[0] * self.size[1] * 3) for _ in range(buffers)]

        def prepare(i: int):
            return self._prepare(player.state_at(origin + start + i / fps, state))
        following = prepare(0) if n else None
        for i in range(n):
            self._draw(following)
            if pipelined and i + 1 < n:
                following = prepare(i + 1)
            pixels = self._read(ring[i % buffers] if ring else None)
            if not pipelined and i + 1 < n:
                following = prepare(i + 1)
            yield i, start + i / fps, (pixels if raw else flip(pixels, self.size))

    def release(self) -> None:
        self.renderer.release()

    def __enter__(self) -> "TakeRenderer":
        return self

    def __exit__(self, *exc) -> None:
        self.release()
