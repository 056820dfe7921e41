"""The frame composer: how a face state becomes a posed face, and a posed face a picture.

Every command that shows the face goes through these two steps, so a control moves the face the
same way in ``live``, ``play``, ``export``, ``render`` and the docs scripts:

1. ``Poser.pose(state) -> PosedFace`` (one-shot: ``pose_face``): the state's levels after the
   expression layer (emotions and action units resolved), the solved vertices, their normals,
   the wrinkles' facet weights, the rigid teeth the jaw carries, and the controls the drawing
   reads besides the rig's: the gaze (``gaze_x``, ``gaze_y``) and the head pose (``head_yaw``,
   ``head_pitch``; ``head_roll`` is kept in the state and not drawn).
2. ``FaceDrawer.draw(posed, camera, dst)``: uploads the posed face into its scene, aims the eyes,
   turns the camera against the head pose (``render/head_pose.py``) and composes the frame into
   ``dst`` (``render/frame.py``).

Work that would repeat the last frame's is skipped: a ``Poser`` solves (and allocates a new
``PosedFace``) only when the rig's levels changed, and reuses one vertex array; a ``FaceDrawer``
uploads only a face it has not uploaded yet and recomputes the eyes' rotations only when the
gaze moved. A ``PosedFace`` is valid until its poser solves again (the vertex array is reused),
which is why a drawer uploads it at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puppeteer.face.controls import ControlSpace, FaceState
from puppeteer.face.eyes import GazePose
from puppeteer.face.solver import DEFAULT_DC, check_combine
from puppeteer.render.background import Backdrop
from puppeteer.render.camera import Camera
from puppeteer.render.context import Rect
from puppeteer.render.frame import FrameRenderer
from puppeteer.render.head_pose import head_camera
from puppeteer.render.scene import FaceScene

#: the face controls the drawing reads itself (the rig does not move them): gaze and head pose
DRAWN_CONTROLS = ("gaze_x", "gaze_y", "head_yaw", "head_pitch")


@dataclass(frozen=True, eq=False)
class PosedFace:
    """One face state, posed: all a drawer needs, all computed on the CPU.

    Attributes:
        levels: (C,) the rig's control levels after the expression layer (``FaceRig.levels``).
        vertices: (N, 3) float64 solved vertices (the poser's reused array).
        normals: (N, 3) unit vertex normals.
        facets: (N,) float32 wrinkle facet weights.
        rigid: (4, 4) transforms of the rigid parts by name (the lower teeth follow the jaw).
        gaze: (gaze_x, gaze_y) control levels, -1..1.
        head: (head_yaw, head_pitch) control levels, -1..1.
    """

    levels: np.ndarray
    vertices: np.ndarray
    normals: np.ndarray
    facets: np.ndarray
    rigid: dict[str, np.ndarray]
    gaze: tuple[float, float]
    head: tuple[float, float]


class Poser:
    """Poses face states on one rig; solves only when the rig's levels changed.

    Args:
        rig: the FaceRig to pose.
        combine, dc: the solver's scheme and contraction step (``FaceRig.solve``).
        wrinkles: raise the muscles' wrinkles (None: the rig's setting).
    """

    def __init__(self, rig, combine: str = "parallel", dc: float = DEFAULT_DC,
                 wrinkles: bool | None = None) -> None:
        check_combine(combine, dc)
        self.rig = rig
        self.combine, self.dc, self.wrinkles = combine, dc, wrinkles
        self.solves = 0
        self._vertices = np.empty((rig.mesh.n_vertices, 3), dtype=np.float64)
        self._last: PosedFace | None = None
        self._space: ControlSpace | None = None
        self._drawn: tuple[int | None, ...] = ()

    def _drawn_levels(self, state: FaceState) -> tuple[float, float, float, float]:
        if state.space is not self._space:
            self._space = state.space
            self._drawn = tuple(state.space.index.get(n) for n in DRAWN_CONTROLS)
        levels = state.levels
        gx, gy, yaw, pitch = (float(levels[i]) if i is not None else 0.0 for i in self._drawn)
        return gx, gy, yaw, pitch

    def pose(self, state: FaceState) -> PosedFace:
        """The posed face of ``state`` (the last one again when nothing it shows changed)."""
        levels = self.rig.levels(state)
        gx, gy, yaw, pitch = self._drawn_levels(state)
        last = self._last
        if last is not None and np.array_equal(levels, last.levels):
            if last.gaze == (gx, gy) and last.head == (yaw, pitch):
                return last
            posed = PosedFace(last.levels, last.vertices, last.normals, last.facets, last.rigid,
                              (gx, gy), (yaw, pitch))
        else:
            solved = self.rig.frame(levels, self.combine, self.dc, out=self._vertices, wrinkles=self.wrinkles)
            posed = PosedFace(levels, solved.vertices, solved.normals, solved.facets, self.rig.rigid(levels),
                              (gx, gy), (yaw, pitch))
            self.solves += 1
        self._last = posed
        return posed


def pose_face(rig, state: FaceState, combine: str = "parallel", dc: float = DEFAULT_DC,
              wrinkles: bool | None = None) -> PosedFace:
    """``state`` posed on ``rig`` once (a ``Poser`` of its own; see ``Poser.pose``)."""
    return Poser(rig, combine, dc, wrinkles).pose(state)


class FaceDrawer:
    """Draws posed faces of one mesh into framebuffers of one size, on one GL context.

    Args:
        ctx: the moderngl context (a window's or a headless EGL one).
        mesh: the rig's mesh (``FaceRig.mesh``).
        size: (width, height) of the frames in pixels.
        samples: MSAA samples for the face (0: none).
        fxaa: antialias each frame with FXAA (``render/fxaa.py``; the export's default).
        iris: iris colour name from configs/face/eyes.toml (None: the config's default).
        scale: the face's render scale (0.25..1; ``render/frame.py`` upscales it to ``size``).
        backdrop: what is behind the face (``render/background.py``: the studio gradient by
            default, a solid key colour, or transparent for frames with alpha).
    """

    def __init__(self, ctx, mesh, size: tuple[int, int], samples: int = 4, fxaa: bool = False,
                 iris: str | None = None, scale: float = 1.0, backdrop: Backdrop | None = None) -> None:
        self.ctx = ctx
        self.scene = FaceScene(ctx, mesh, iris=iris, backdrop=backdrop)
        self.backdrop = self.scene.background.backdrop
        self.eyes = self.scene.eyes
        self.samples, self.fxaa = samples, fxaa
        self.frames = FrameRenderer(ctx, size, samples, fxaa=fxaa, scale=scale)
        self._uploaded: np.ndarray | None = None
        self._gaze: tuple[float, float] | None = None
        self._gaze_pose: GazePose | None = None

    @property
    def size(self) -> tuple[int, int]:
        return self.frames.size

    def resize(self, size: tuple[int, int]) -> None:
        """Draw at ``size`` from now on (a window was resized)."""
        if tuple(size) == self.frames.size:
            return
        scale = self.frames.scale
        self.frames.release()
        self.frames = FrameRenderer(self.ctx, size, self.samples, fxaa=self.fxaa, scale=scale)

    def set_scale(self, scale: float) -> None:
        """Draw the face at ``scale`` of the frame size from the next frame on (``render/scale.py``)."""
        self.frames.set_scale(scale)

    def gaze_pose(self, gaze: tuple[float, float]) -> GazePose | None:
        """The eyes' rotations for (gaze_x, gaze_y) (None for a face without eyes)."""
        if self.eyes is None:
            return None
        if gaze != self._gaze:
            self._gaze = gaze
            self._gaze_pose = self.eyes.gaze_rotations(*gaze)
        return self._gaze_pose

    def draw(self, posed: PosedFace, camera: Camera, dst=None, gaze: GazePose | None = None) -> Rect | None:
        """Draw ``posed`` seen by ``camera`` (turned against the head pose) into ``dst`` (default:
        the frame renderer's own target); the face's rectangle, None when it is off screen.

        ``gaze``: a GazePose to draw instead of the posed gaze controls (a look-at point)."""
        if posed.levels is not self._uploaded:
            self.scene.update(posed.vertices, posed.normals, posed.facets, rigid=posed.rigid)
            self._uploaded = posed.levels
        pose = gaze if gaze is not None else self.gaze_pose(posed.gaze)
        return self.frames.render(self.scene, head_camera(camera, *posed.head), pose, dst=dst)

    def release(self) -> None:
        self.frames.release()
        self.scene.release()
