"""Reading the frames a loop draws back to the CPU, one frame late, so that solving and drawing overlap.

On llvmpipe the draw calls of a frame run on the rasterizer's threads after they are flushed;
reading the pixels waits for them. Read at once, the frame's solve and its draw take turns on
the two cores. ``Readback`` instead reads frame i in frame i+1, after the loop posed frame i+1
(``FrameLoop.before_draw``) and before it draws it: the numpy solve of frame i+1 runs while the
rasterizer still draws frame i, and the read then finds it (nearly) done. The pixels are those
of reading each frame at once (the same states reach the same draw calls).

Frames go to ``consumer(index, raw)`` as packed RGB bytes, bottom row first (as GL reads them);
with ``buffers`` > 0 they are read into that many reused bytearrays in turn, so a consumer must
be done with a frame ``buffers`` frames later (the video writer's queue is sized for it).
"""

from __future__ import annotations

from typing import Callable

import numpy as np


def flip(raw: bytes, size: tuple[int, int], components: int = 3) -> np.ndarray:
    """Bottom-up packed RGB (or RGBA) bytes -> (height, width, components) top row first."""
    return np.frombuffer(raw, np.uint8).reshape(size[1], size[0], components)[::-1]


def read_raw(fbo, into: bytearray | None = None, components: int = 3):
    """``fbo``'s colour as packed RGB bytes (RGBA with ``components`` 4, premultiplied over a
    transparent backdrop), bottom row first (into ``into`` when given)."""
    if into is None:
        return fbo.read(components=components, alignment=1)
    fbo.read_into(into, components=components, alignment=1)
    return into


class Readback:
    """Hands each frame a loop drew to ``consumer``: ``drawn(index)`` after each step, ``finish()``
    after the last; plugged into the loop's ``before_draw`` (``attach``) to read there.

    Args:
        fbo: the framebuffer the loop draws into (``surface.fbo``).
        consumer: ``consumer(index, raw)`` for every frame, in order.
        buffers: reused read buffers (0: a new bytes object per frame).
        components: 3 for RGB, 4 for RGBA (frames over a transparent backdrop).
    """

    def __init__(self, fbo, consumer: Callable[[int, object], None], buffers: int = 0,
                 components: int = 3) -> None:
        self.fbo = fbo
        self.consumer = consumer
        self.components = components
        width, height = fbo.size
        self._ring = [bytearray(width * height * components) for _ in range(buffers)]
        self._pending: int | None = None
        self.read = 0

    def attach(self, loop) -> "Readback":
        """Read in ``loop``'s ``before_draw``: after the next frame is posed, before it is drawn."""
        loop.before_draw.append(self.collect)
        return self

    def drawn(self, index: int) -> None:
        """Frame ``index`` was drawn (and flushed: ``OffscreenSurface(wait=False).present``)."""
        self._pending = index

    def collect(self) -> None:
        """Read the frame drawn last (if not read yet) and hand it to the consumer."""
        index, self._pending = self._pending, None
        if index is None:
            return
        raw = read_raw(self.fbo, self._ring[self.read % len(self._ring)] if self._ring else None,
                       self.components)
        self.read += 1
        self.consumer(index, raw)

    def finish(self) -> None:
        """Read the last frame (the loop ended after drawing it)."""
        self.collect()
