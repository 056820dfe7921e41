"""The contract between the frame loop and what plugs into it: defined in
``puppeteer.pipeline.types`` (which every layer may import) and named here too, where the app's
modules and older imports look for it."""

from __future__ import annotations

from puppeteer.pipeline.types import Frame, FrameHook, StateSource

__all__ = ["Frame", "FrameHook", "StateSource"]
