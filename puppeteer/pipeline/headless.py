"""The frame composer headless: one rig, one size, one EGL context, any number of face states.

``puppeteer render``, the docs scripts, batch renders and the take exporter draw through this
class: ``image(state)`` poses ``state`` (``Poser``) and draws it (``FaceDrawer``) into an
``OffscreenSurface``, the same surface, poser and drawer a frame loop uses (``loop(...)`` makes
one that shares them), so a state gives the same pixels here as in the live loop and in an
export at the same size and antialiasing.
"""

from __future__ import annotations

from typing import Self

import numpy as np
from PIL import Image

from puppeteer.face.controls import FaceState
from puppeteer.face.solver import DEFAULT_DC
from puppeteer.inputs.events import EventQueue
from puppeteer.pipeline.camera import default_camera
from puppeteer.pipeline.compose import FaceDrawer, PosedFace, Poser
from puppeteer.pipeline.loop import FrameLoop
from puppeteer.pipeline.readback import flip, read_raw
from puppeteer.pipeline.surface import OffscreenSurface
from puppeteer.render.background import Backdrop, straight_alpha
from puppeteer.render.camera import VIEWS, Camera


class HeadlessFace:
    """Draws face states of ``rig`` headless at ``size``.

    Args:
        rig: the FaceRig (the default head, or a rigged ``--face``).
        size: (width, height) in pixels.
        view: the camera preset (VIEWS) the head pose turns from; a Camera for any other.
        samples: MSAA samples (4 as the live window; 0: none).
        fxaa: FXAA after drawing (the export's default antialiasing).
        iris: iris colour name from configs/face/eyes.toml.
        combine, dc, wrinkles: the solver's options (``Poser``).
        wait: the surface's ``present`` waits for the GL work (False for pipelined exports).
        backdrop: what is behind the face (``render/background.py``); a transparent one gives
            RGBA pixels (``components`` 4), premultiplied as drawn, straight alpha in ``image``.
    """

    def __init__(self, rig, size: tuple[int, int] = (800, 800), view: str | Camera = "front",
                 samples: int = 4, fxaa: bool = False, iris: str | None = None,
                 combine: str = "parallel", dc: float = DEFAULT_DC, wrinkles: bool | None = None,
                 wait: bool = True, backdrop: Backdrop | None = None) -> None:
        if not isinstance(view, Camera) and view not in VIEWS:
            Camera.preset(view, np.zeros((1, 3)))  # raises the UserError naming the views
        self.rig = rig
        self.poser = Poser(rig, combine, dc, wrinkles)
        self.surface = OffscreenSurface(size, wait=wait)
        try:
            self.size = self.surface.size
            self.drawer = FaceDrawer(self.surface.ctx, rig.mesh, self.size, samples, fxaa=fxaa, iris=iris,
                                     backdrop=backdrop)
        except BaseException:
            self.surface.close()
            raise
        self.backdrop = self.drawer.backdrop
        self.components = 4 if self.backdrop.alpha else 3
        self.view = view
        self.camera = view if isinstance(view, Camera) else default_camera(rig.mesh, self.size, view)

    def preset(self, view: str) -> Camera:
        """The preset camera ``view`` framing this rig at this size."""
        return default_camera(self.rig.mesh, self.size, view)

    def pose(self, state: FaceState) -> PosedFace:
        return self.poser.pose(state)

    def draw(self, state: FaceState | PosedFace, camera: Camera | None = None, look_at=None) -> None:
        """Pose ``state`` (unless it is posed already) and draw it into the surface.

        ``camera``: instead of this renderer's (a close-up); ``look_at``: a point (cm) both
        eyes aim at instead of the gaze controls."""
        posed = state if isinstance(state, PosedFace) else self.poser.pose(state)
        eyes = self.drawer.eyes
        gaze = eyes.look_at(look_at) if look_at is not None and eyes is not None else None
        self.drawer.draw(posed, self.camera if camera is None else camera, dst=self.surface.fbo, gaze=gaze)

    def raw(self, into: bytearray | None = None):
        """The surface's pixels as packed RGB (RGBA over a transparent backdrop) bytes, bottom
        row first (as GL reads them)."""
        return read_raw(self.surface.fbo, into, self.components)

    def pixels(self, state: FaceState | PosedFace, camera: Camera | None = None, look_at=None) -> np.ndarray:
        """(height, width, 3) uint8 RGB of one face state, top row first ((h, w, 4)
        premultiplied RGBA over a transparent backdrop)."""
        self.draw(state, camera, look_at)
        return flip(self.raw(), self.size, self.components)

    def image(self, state: FaceState | PosedFace, camera: Camera | None = None, look_at=None) -> Image.Image:
        """One face state as a PIL image: RGB, or RGBA with straight alpha over a transparent
        backdrop."""
        pixels = self.pixels(state, camera, look_at)
        if self.components == 4:
            return Image.fromarray(straight_alpha(pixels), "RGBA")
        return Image.fromarray(np.ascontiguousarray(pixels), "RGB")

    def loop(self, state: FaceState, clock, engine=None, queue: EventQueue | None = None) -> FrameLoop:
        """A frame loop drawing into this surface with this poser, drawer and camera."""
        loop = FrameLoop(self.surface, self.rig, state, engine, queue or EventQueue(), clock,
                         samples=self.drawer.samples, poser=self.poser, drawer=self.drawer)
        loop.camera = self.camera
        return loop

    def release(self) -> None:
        self.drawer.release()
        self.surface.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.release()
