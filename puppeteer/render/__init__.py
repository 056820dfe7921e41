"""Drawing the face with moderngl: skin, eyeballs, backdrop, camera, offscreen and window targets.

Context creation (``context.py`` headless EGL, ``window.py`` GLFW) is kept apart from drawing
(``scene.py`` and the renderers it composes), which takes a context and a framebuffer from its
caller. ``render_image`` / ``OffscreenRenderer`` draw a given mesh headless; face states are posed
and drawn by the frame composer above this package (``puppeteer.pipeline``).

The names below are loaded when first used (PEP 562): importing one small module of this
package (``render.background``, ``render.scale``) must not load every renderer, the face model
and scipy with it, or a command that only checks its arguments (``puppeteer live --config
typo.toml``) pays a second of imports before it can say what is wrong.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from puppeteer.render.camera import VIEWS, Camera
    from puppeteer.render.context import OffscreenTarget, RenderUnavailable, headless_context
    from puppeteer.render.frame import FrameRenderer
    from puppeteer.render.offscreen import OffscreenRenderer, render_image
    from puppeteer.render.size import parse_size
    from puppeteer.render.scene import FaceScene

_WHERE = {"VIEWS": "camera", "Camera": "camera", "OffscreenTarget": "context", "RenderUnavailable": "context",
          "headless_context": "context", "FrameRenderer": "frame", "OffscreenRenderer": "offscreen",
          "parse_size": "size", "render_image": "offscreen", "FaceScene": "scene"}

__all__ = ["VIEWS", "Camera", "FaceScene", "FrameRenderer", "OffscreenRenderer", "OffscreenTarget",
           "RenderUnavailable", "headless_context", "parse_size", "render_image"]


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value
