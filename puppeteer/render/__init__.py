"""Drawing the face with moderngl: skin, eyeballs, backdrop, camera, offscreen and window targets.

Context creation (``context.py`` headless EGL, ``window.py`` GLFW) is kept apart from drawing
(``scene.py`` and the renderers it composes), which takes a context and a framebuffer from its
caller. ``render_image`` / ``OffscreenRenderer`` draw a given mesh headless; face states are posed
and drawn by the frame composer above this package (``puppeteer.pipeline``).
"""

from puppeteer.render.camera import VIEWS, Camera
from puppeteer.render.context import OffscreenTarget, RenderUnavailable, headless_context
from puppeteer.render.frame import FrameRenderer
from puppeteer.render.offscreen import OffscreenRenderer, parse_size, render_image
from puppeteer.render.scene import FaceScene

__all__ = ["VIEWS", "Camera", "FaceScene", "FrameRenderer", "OffscreenRenderer", "OffscreenTarget",
           "RenderUnavailable", "headless_context", "parse_size", "render_image"]
