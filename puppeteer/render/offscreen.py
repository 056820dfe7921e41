"""Headless drawing of a mesh in a given pose: vertices in, PIL image out.

``OffscreenRenderer`` keeps one EGL context, scene and target alive across frames;
``render_image`` is its one-call form. They draw what they are given (the renderer's tests and
tools use them); a *face state* is posed and drawn by the frame composer instead
(``puppeteer.pipeline.headless.HeadlessFace``: ``render``, export, docs), which turns the head
and aims the eyes from the state's controls as the live loop does. ``parse_size`` and
``portrait_points`` (what a preset camera frames) are shared by both.
"""

from __future__ import annotations

import numpy as np
from PIL import Image

from puppeteer.face.eyes import GazePose
from puppeteer.face.mesh import FaceMesh
from puppeteer.render.camera import VIEWS, Camera
from puppeteer.render.context import headless_context
from puppeteer.render.frame import FrameRenderer
from puppeteer.render.scene import FaceScene
from puppeteer.render.size import MAX_SIDE, parse_size

__all__ = ["MAX_SIDE", "OffscreenRenderer", "parse_size", "portrait_points", "render_image"]


def portrait_points(mesh: FaceMesh, below_chin: float = 0.15) -> np.ndarray:
    """The rest vertices a portrait frames: the head down to a little below the chin.

    A head that comes with a neck would otherwise be framed neck and all, leaving the face
    small; with a ``chin`` landmark the frame ends ``below_chin`` of the chin-to-crown height
    under the chin (the neck runs out of the picture as in a portrait photograph). Without
    one, every vertex is framed.
    """
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    chin = mesh.landmarks.get("chin")
    if chin is None:
        return vertices
    top = vertices[:, 1].max()
    keep = vertices[:, 1] >= chin[1] - below_chin * (top - chin[1])
    return vertices[keep] if keep.sum() >= 4 else vertices


class OffscreenRenderer:
    """Renders frames of one mesh at one size without a display.

    Args:
        mesh: the face mesh (rest vertices frame the camera presets).
        size: (width, height) in pixels.
        samples: MSAA samples per pixel (4; 0 turns multisampling off).
        iris: iris colour name from configs/face/eyes.toml.
        ctx: an existing moderngl context to draw with; a headless EGL one is created if None.
        fxaa: antialias each frame with FXAA after drawing it (``fxaa.py``; with samples 0 the
            export's default).
    """

    def __init__(self, mesh: FaceMesh, size: tuple[int, int] = (800, 800), samples: int = 4,
                 iris: str | None = None, ctx=None, fxaa: bool = False) -> None:
        self._own_ctx = ctx is None
        self.ctx = headless_context() if ctx is None else ctx
        self.mesh = mesh
        self.size = (int(size[0]), int(size[1]))
        self.scene = FaceScene(self.ctx, mesh, iris=iris)
        self.frames = FrameRenderer(self.ctx, self.size, samples, fxaa=fxaa)

    def camera(self, view: str = "front") -> Camera:
        """The preset camera ``view`` (one of VIEWS) framing the rest head at this size."""
        return Camera.preset(view, portrait_points(self.mesh), aspect=self.size[0] / self.size[1])

    def pose(self, gaze=(0.0, 0.0), look_at=None) -> GazePose | None:
        """A GazePose from (gaze_x, gaze_y) controls, a look-at point, or a GazePose as is."""
        if isinstance(gaze, GazePose):
            return gaze
        if self.scene.eyes is None:
            return None
        gx, gy = gaze
        return self.scene.eyes.pose(gx, gy, look_at)

    def render(self, vertices: np.ndarray | None = None, normals: np.ndarray | None = None,
               view: str | Camera = "front", gaze=(0.0, 0.0), look_at=None,
               facets: np.ndarray | None = None, rigid: dict[str, np.ndarray] | None = None) -> Image.Image:
        """One frame: posed vertices (rest if None), normals (computed if None), a view name or
        a Camera, the gaze as controls, a GazePose, or a look-at point (cm), the wrinkles'
        facet weights (FaceRig.frame; none if None) and the rigid parts' transforms
        (``FaceRig.rigid(state)``: the jaw moves the lower teeth; None: at rest)."""
        if vertices is None:
            vertices = self.mesh.vertices
        self.scene.update(vertices, normals, facets, rigid=rigid)
        camera = view if isinstance(view, Camera) else self.camera(view)
        self.frames.render(self.scene, camera, self.pose(gaze, look_at))
        return self.frames.read_image()

    def release(self) -> None:
        self.frames.release()
        self.scene.release()
        if self._own_ctx:
            self.ctx.release()

    def __enter__(self) -> "OffscreenRenderer":
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def render_image(mesh: FaceMesh, vertices: np.ndarray | None = None, normals: np.ndarray | None = None,
                 size: tuple[int, int] = (800, 800), view: str = "front", gaze=(0.0, 0.0),
                 look_at=None, iris: str | None = None, samples: int = 4,
                 facets: np.ndarray | None = None, rigid: dict[str, np.ndarray] | None = None) -> Image.Image:
    """Render one frame headless and return it as a PIL RGB image (see OffscreenRenderer.render).

    ``view`` is one of VIEWS ("front", "three-quarter", "side"); an unknown name, iris colour
    or sample count raises UserError with the valid choices.
    """
    if not isinstance(view, Camera) and view not in VIEWS:
        Camera.preset(view, mesh.vertices)  # raises the UserError naming the views
    with OffscreenRenderer(mesh, size, samples, iris) as renderer:
        return renderer.render(vertices, normals, view, gaze, look_at, facets, rigid)
