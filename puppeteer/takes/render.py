"""Render a take offscreen, frame by frame, the same way every time.

Frame ``i`` of an export at ``fps`` shows take time ``i / fps`` exactly (the frame loop on a
fixed-step clock, not the wall clock), sampled by the TakePlayer and posed and drawn by the
frame composer (``pipeline/compose.py``, as live and ``render`` do) into one EGL context, so two
renders of a take give the same pixels (the determinism test compares their hashes). The head pose controls turn the
camera the other way round the head (yaw and pitch; roll is not drawn), so the face turns on
screen while the rig stays the rig; the gaze controls aim the eyes.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Iterator

import numpy as np

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.pipeline.clock import FixedClock
from puppeteer.pipeline.headless import HeadlessFace
from puppeteer.pipeline.readback import Readback, flip
from puppeteer.render.antialias import EXPORT_DEFAULT, Antialias, antialias, from_samples
from puppeteer.takes.player import TakePlayer
from puppeteer.takes.take import Take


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


class TakeSource:
    """The state source of an export: the take at ``origin + t`` for loop time ``t`` (exactly)."""

    def __init__(self, player: TakePlayer, origin: float) -> None:
        self.player, self.origin = player, origin

    def apply(self, time: float, state: FaceState) -> None:
        self.player.state_at(self.origin + time, state)

    def close(self) -> None:
        pass


class TakeRenderer(HeadlessFace):
    """Draws face states and takes headless at ``size``; one EGL context for all frames.

    Args:
        size: (width, height) in pixels.
        view: camera preset (VIEWS) the head pose turns from.
        samples: MSAA samples, for an MSAA mode by count (4: ``msaa4``, as the live window; 0: none).
        lod: level of detail of the default head.
        rig: a FaceRig to draw instead (an imported face, ``--face RIGDIR``).
        aa: antialiasing mode by name (``render/antialias.py``); with neither this nor
            ``samples``, the export's default, ``fxaa``.
        backdrop: what is behind the face (``render/background.py``); transparent gives RGBA
            frames (``components`` 4, premultiplied).
    """

    def __init__(self, size: tuple[int, int] = (1280, 720), view: str = "front", samples: int | None = None,
                 lod: int = 0, iris: str | None = None, rig=None, aa: str | None = None,
                 backdrop=None) -> None:
        self.aa = choose_antialias(aa, samples)
        super().__init__(rig if rig is not None else default_rig(lod), size, view, self.aa.samples,
                         fxaa=self.aa.fxaa, iris=iris, wait=False, backdrop=backdrop)

    def render_raw(self, state: FaceState) -> bytes:
        """One face state as packed RGB bytes, bottom row first (as GL reads them)."""
        self.draw(state)
        return self.raw()

    def render(self, state: FaceState) -> np.ndarray:
        """(height, width, 3) uint8 RGB of one face state, top row first (RGBA, premultiplied,
        over a transparent backdrop)."""
        return flip(self.render_raw(state), self.size, self.components)

    def frames(self, take: Take, fps: float, start: float = 0.0, end: float | None = None,
               player: TakePlayer | None = None, raw: bool = False, buffers: int = 0) -> Iterator[tuple[int, float, np.ndarray]]:
        """(index, take time, pixels) for every export frame of ``take`` from ``start`` to ``end``
        (``raw``: the bottom-up bytes of ``render_raw`` instead of an array).

        The frames are a frame loop's (``pipeline/loop.py``) on a fixed clock: frame i shows take
        time ``start + i / fps``. Frame i is read back after frame i+1 was sampled and solved, so
        the solver's numpy work and llvmpipe's drawing overlap on two cores
        (``pipeline/readback.py``); the pixels are those of ``render`` one state at a time
        (the export tests compare them). ``buffers`` > 0: raw
        frames are read into that many reused bytearrays in turn, so a consumer must be done
        with a frame ``buffers`` frames later (the video writer's queue is sized for it); 0: a
        new bytes object per frame.
        """
        player = player or TakePlayer(take)
        end = take.duration if end is None else min(end, take.duration)
        origin = float(take.times[0])
        n = frame_count(max(0.0, end - start), fps)
        loop = self.loop(FaceState(take.space), FixedClock(fps))
        loop.sources.append(TakeSource(player, origin + start))
        ready: deque = deque()
        readback = Readback(self.surface.fbo, lambda i, pixels: ready.append((i, pixels)), buffers,
                            self.components).attach(loop)

        def handed():
            while ready:
                i, pixels = ready.popleft()
                yield i, start + i / fps, (pixels if raw else flip(pixels, self.size, self.components))
        for i in range(n):
            loop.step()
            readback.drawn(i)
            yield from handed()
        readback.finish()
        yield from handed()
