"""The frame contract (Frame, StateSource, FrameHook): defined in ``puppeteer.pipeline.types``
with the other seams of the frame loop; this module keeps its import path working."""

from __future__ import annotations

from puppeteer.pipeline.types import Frame, FrameHook, StateSource

__all__ = ["Frame", "FrameHook", "StateSource"]
