"""Render a take offscreen, frame by frame, the same way every time.

Frame ``i`` of an export at ``fps`` shows take time ``i / fps`` exactly (a fixed-step clock, not
the wall clock), sampled by the TakePlayer, solved by the rig (a pure function of the levels)
and drawn by the offscreen renderer into the same EGL context, so two renders of a take give the
same pixels (the determinism test compares their hashes). The head pose controls turn the
camera the other way round the head (yaw and pitch; roll is not drawn), so the face turns on
screen while the rig stays the rig; the gaze controls aim the eyes.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Iterator

import numpy as np

from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.render.camera import MAX_ELEVATION, VIEWS
from puppeteer.takes.openface import HEAD_RANGE
from puppeteer.takes.player import TakePlayer
from puppeteer.takes.take import Take


def flip(raw: bytes, size: tuple[int, int]) -> np.ndarray:
    """Bottom-up packed RGB bytes -> (height, width, 3) top row first."""
    return np.frombuffer(raw, np.uint8).reshape(size[1], size[0], 3)[::-1]


def head_camera(base, state: FaceState):
    """``base`` orbited against the head pose of ``state`` (head_yaw, head_pitch; -1..1 = 45 degrees)."""
    space = state.space
    yaw = float(state.levels[space.index["head_yaw"]]) if "head_yaw" in space.index else 0.0
    pitch = float(state.levels[space.index["head_pitch"]]) if "head_pitch" in space.index else 0.0
    if not yaw and not pitch:
        return base
    elevation = float(np.clip(base.elevation - pitch * HEAD_RANGE, -MAX_ELEVATION, MAX_ELEVATION))
    return replace(base, azimuth=base.azimuth - yaw * HEAD_RANGE, elevation=elevation)


def frame_count(duration: float, fps: float) -> int:
    """Frames of an export at ``fps`` covering 0..duration (both ends)."""
    return int(math.floor(duration * fps + 1e-9)) + 1


class TakeRenderer:
    """Draws face states headless at ``size``; one EGL context for all frames.

    Args:
        size: (width, height) in pixels.
        view: camera preset (VIEWS) the head pose turns from.
        samples: MSAA samples (4 as the live window; 0 for speed).
        lod: level of detail of the default head.
        rig: a FaceRig to draw instead (an imported face, ``--face RIGDIR``).
    """

    def __init__(self, size: tuple[int, int] = (1280, 720), view: str = "front", samples: int = 4,
                 lod: int = 0, iris: str | None = None, rig=None) -> None:
        from puppeteer.render.camera import Camera
        from puppeteer.render.offscreen import OffscreenRenderer
        if view not in VIEWS:
            Camera.preset(view, np.zeros((1, 3)))  # raises the UserError naming the views
        self.rig = rig if rig is not None else default_rig(lod)
        self.renderer = OffscreenRenderer(self.rig.mesh, size, samples, iris)
        self.base = self.renderer.camera(view)
        self.size = self.renderer.size
        self._vertices = np.empty_like(self.rig.mesh.vertices)

    def camera(self, state: FaceState):
        return head_camera(self.base, state)

    def render_raw(self, state: FaceState) -> bytes:
        """One face state as packed RGB bytes, bottom row first (as GL reads them; no copy)."""
        r = self.renderer
        vertices = self.rig.solve(state, out=self._vertices)
        r.scene.update(vertices, self.rig.normals(vertices))
        r.frames.render(r.scene, self.camera(state), r.pose((state.get("gaze_x"), state.get("gaze_y"))))
        return r.frames.target.resolved.read(components=3, alignment=1)

    def render(self, state: FaceState) -> np.ndarray:
        """(height, width, 3) uint8 RGB of one face state, top row first."""
        return flip(self.render_raw(state), self.size)

    def frames(self, take: Take, fps: float, start: float = 0.0, end: float | None = None,
               player: TakePlayer | None = None, raw: bool = False) -> Iterator[tuple[int, float, np.ndarray]]:
        """(index, take time, pixels) for every export frame of ``take`` from ``start`` to ``end``
        (``raw``: the bottom-up bytes of ``render_raw`` instead of an array)."""
        player = player or TakePlayer(take)
        end = take.duration if end is None else min(end, take.duration)
        state = FaceState(take.space)
        for i in range(frame_count(max(0.0, end - start), fps)):
            t = start + i / fps
            player.state_at(float(take.times[0]) + t, state)
            yield i, t, (self.render_raw(state) if raw else self.render(state))

    def release(self) -> None:
        self.renderer.release()

    def __enter__(self) -> "TakeRenderer":
        return self

    def __exit__(self, *exc) -> None:
        self.release()
