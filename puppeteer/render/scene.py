"""One face as drawn: backdrop, skin, the inside of the mouth and eyeballs, into a framebuffer.

The scene owns the renderers and knows the screen-space extent of what it draws (the
bounding box of the current vertices and the eyeballs), which ``frame.py`` uses to restrict
multisampling to the face. It never creates a context or a framebuffer.
"""

from __future__ import annotations

import moderngl
import numpy as np

from puppeteer.face.eyes import EyeModel, GazePose
from puppeteer.face.mesh import FaceMesh
from puppeteer.render.background import Background, Backdrop
from puppeteer.render.camera import Camera
from puppeteer.render.eye_renderer import EyeRenderer
from puppeteer.render.face_renderer import FaceRenderer
from puppeteer.render.lashes import LashRenderer
from puppeteer.render.lights import Studio
from puppeteer.render.mouth_renderer import MouthRenderer, has_mouth


def has_eyes(mesh: FaceMesh) -> bool:
    return all(f"eye_{side}_center" in mesh.landmarks for side in ("right", "left"))


class FaceScene:
    """Background, skin, and when the mesh has what they need, the mouth's inside and eyeballs.

    Args:
        ctx: the moderngl context to draw with (EGL headless or a window's).
        mesh: the face; its rest vertices are drawn until ``update`` is called.
        eyes: the eye model; built from the mesh's landmarks when omitted and available.
        iris: iris colour name from configs/face/eyes.toml (default from the config).
        backdrop: what is behind the face (``render/background.py``; default the studio gradient).
    """

    def __init__(self, ctx: moderngl.Context, mesh: FaceMesh, eyes: EyeModel | None = None,
                 iris: str | None = None, studio: Studio | None = None, backdrop: Backdrop | None = None) -> None:
        self.ctx = ctx
        self.mesh = mesh
        self.studio = studio or Studio()
        if eyes is None and has_eyes(mesh):
            eyes = EyeModel.from_mesh(mesh)
        self.eyes = eyes
        self.background = Background(ctx, self.studio, backdrop)
        self.face = FaceRenderer(ctx, mesh, self.studio)
        self.eye_renderer = EyeRenderer(ctx, eyes, iris, self.studio) if eyes is not None else None
        self.mouth = MouthRenderer(ctx, mesh, self.studio) if has_mouth(mesh) else None
        self.lashes = LashRenderer(ctx, mesh, self.studio) if eyes is not None else None
        if self.mouth is not None:
            # the cavity closes the mouth opening: the skin's back faces need not be drawn there
            rim = set(self.mouth.interior.rim.tolist())
            self.face.loops = [loop for loop in self.face.loops if not set(loop.tolist()) <= rim]

    def update(self, vertices: np.ndarray, normals: np.ndarray | None = None,
               facets: np.ndarray | None = None, rigid: dict[str, np.ndarray] | None = None) -> None:
        """This frame's posed vertices (N, 3), unit normals (computed if None), wrinkle facet
        weights (N,) (see FaceRig.frame; none if None) and the rigid parts' transforms
        (``FaceRig.rigid``: the jaw moves the lower teeth; None: at rest)."""
        self.face.update(vertices, normals, facets)
        if self.mouth is not None:
            self.mouth.update(vertices, rigid)
        if self.lashes is not None:
            self.lashes.update(vertices, self.face.normals)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(min, max) corners of everything drawn except the backdrop."""
        lo, hi = self.face.lo, self.face.hi
        if self.eyes is not None:
            r = self.eyes.radius * 1.15  # the cornea bulges out of the ball
            centres = np.array([e.centre for e in self.eyes.eyes.values()])
            lo = np.minimum(lo, centres.min(axis=0) - r)
            hi = np.maximum(hi, centres.max(axis=0) + r)
        return lo, hi

    def draw(self, camera: Camera, fbo: moderngl.Framebuffer, pose: GazePose | None = None,
             background: bool = True) -> None:
        """Draw the backdrop (unless ``background`` is False), the skin and the eyes into fbo."""
        if background:
            self.background.draw(fbo)
        self.face.draw(camera, fbo)
        if self.mouth is not None:
            self.mouth.draw(camera, fbo)
        if self.eye_renderer is not None:
            self.eye_renderer.draw(camera, fbo, pose)
        if self.lashes is not None:
            self.lashes.draw(camera, fbo)

    def release(self) -> None:
        self.background.release()
        self.face.release()
        if self.mouth is not None:
            self.mouth.release()
        if self.eye_renderer is not None:
            self.eye_renderer.release()
        if self.lashes is not None:
            self.lashes.release()
