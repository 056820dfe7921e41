"""One batch item to one picture and its ground truth: the batch's single call into the renderer.

``render_item`` is the only place the batch poses and draws a face. It goes through the
project's one frame composer (``pipeline/compose.py``: ``Poser.pose`` then ``FaceDrawer.draw``
into an ``OffscreenSurface``), as ``puppeteer render``, the live loop and the exporter do, so
an item's picture is the one those commands show for the same state (the head pose turns the
view, the gaze aims the eyes), over the backdrop those commands take as ``--background``
(``render/background.py``: the studio gradient, a key colour, or transparent, which gives an
RGBA picture with straight alpha as PNG stores it). Everything else in the batch (design,
storage, engines) only sees ``Rendered``.

Rigs and renderers are kept per thread, because a GL context belongs to the thread that made
it: a process-pool worker has one thread, a dask worker may run its tasks on more than one.
At most ``KEEP`` drawers (one per face, size, anti-aliasing and iris) stay alive per thread,
all in the thread's ONE context: moderngl does not make a context current before each call, so
a renderer in a second context would draw with the objects of whichever context was made last
(a blue-eyed item drawn with the brown iris of the renderer made after it).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from puppeteer.batch import factors as known
from puppeteer.batch import landmarks

KEEP = 4
_local = threading.local()


@dataclass
class Rendered:
    """The picture (PIL image: RGB, or RGBA with straight alpha over a transparent backdrop),
    the levels the solver got ({control: level}), the named landmarks ({name: (x, y, visible)}
    in image pixels, top-left origin), for a face rigged from the MediaPipe mesh its 468 points
    ({"mp.<k>": (x, y, visible)}; else empty), and ARKit's 52 blendshape weights of the item's
    state ({shape: weight in 0..1}, ``face/arkit.py``, in ``ARKIT_SHAPES`` order)."""

    image: object
    levels: dict[str, float]
    landmarks: dict[str, tuple[float, float, bool]]
    mediapipe: dict[str, tuple[float, float, bool]]
    arkit: dict[str, float]


def face_state(factors: dict, ramp: float = 1.0):
    """The FaceState an item's face targets describe, scaled towards rest by a clip's ``ramp``
    (gaze and head pose are not ramped: a clip is an expression coming and going)."""
    from puppeteer.face.controls import FaceState
    space = known.space()
    state = FaceState(space)
    intensity = float(factors.get("intensity", 1.0))
    for name, value in factors.items():
        if name in known.CATEGORICAL:
            if value != known.NEUTRAL:
                state.set(f"{name}:{value}", intensity * ramp)
        elif not known.is_setting(name):
            if ":" in name or name in known.POSE_TARGETS:
                level = value * (1.0 if name in known.POSE_TARGETS else ramp)
            else:
                rest = space.control(name).rest
                level = rest + (value - rest) * ramp
            state.set(name, level)
    return state


def _cache() -> tuple[dict, OrderedDict]:
    if not hasattr(_local, "rigs"):
        _local.rigs, _local.renderers, _local.ctx = {}, OrderedDict(), None
    return _local.rigs, _local.renderers


def _context():
    """This thread's GL context (made on first use)."""
    from puppeteer.render.context import headless_context
    _cache()
    if _local.ctx is None:
        _local.ctx = headless_context()
    return _local.ctx


def _rig(face: str, lod: int):
    rigs, _ = _cache()
    key = (face, lod)
    if key not in rigs:
        if face == "default":
            from puppeteer.face.rig import default_rig
            rig = default_rig(lod)
        else:
            from puppeteer.face.anymesh.rigdir import face_rig
            rig = face_rig(face)
        from puppeteer.face.arkit import arkit_table
        points = landmarks.anchors(rig.mesh)
        mesh_points = None if face == "default" else landmarks.mediapipe(face, rig.mesh)
        rigs[key] = (rig, points, mesh_points, arkit_table(known.space(), rig))
    return rigs[key]


class _Drawing:
    """An offscreen surface in the thread's context and the composer's drawer for it."""

    def __init__(self, mesh, size: tuple[int, int], antialias: str, iris: str, background: str) -> None:
        from puppeteer.pipeline.compose import FaceDrawer
        from puppeteer.pipeline.surface import OffscreenSurface
        from puppeteer.render.background import parse_backdrop
        ctx = _context()
        self.surface = OffscreenSurface(size, ctx=ctx)
        samples = 4 if antialias == "msaa" else 0
        self.drawer = FaceDrawer(ctx, mesh, self.surface.size, samples, fxaa=antialias == "fxaa", iris=iris,
                                 backdrop=parse_backdrop(background))
        self.alpha = self.drawer.backdrop.alpha

    def release(self) -> None:
        self.drawer.release()
        self.surface.close()


def _renderer(face: str, lod: int, mesh, size: tuple[int, int], antialias: str, iris: str,
              background: str) -> _Drawing:
    _, renderers = _cache()
    key = (face, lod, size, antialias, iris, background)
    if key in renderers:
        renderers.move_to_end(key)
        return renderers[key]
    while len(renderers) >= KEEP:
        renderers.popitem(last=False)[1].release()
    renderer = _Drawing(mesh, size, antialias, iris, background)
    renderers[key] = renderer
    return renderer


def render_item(factors: dict, ramp: float = 1.0, face_path: str | None = None) -> Rendered:
    """Pose and draw one item. ``face_path`` is the item's ``face`` resolved to a folder (None
    for the built-in head)."""
    from puppeteer.pipeline.camera import default_camera
    from puppeteer.pipeline.compose import Poser
    from puppeteer.pipeline.surface import read_image
    from puppeteer.render.head_pose import head_camera
    from puppeteer.render.size import parse_size
    face = face_path or "default"
    lod = int(factors["lod"])
    size = parse_size(factors["size"])
    rig, anchors, mesh_points, arkit = _rig(face, lod)
    state = face_state(factors, ramp)
    posed = Poser(rig, factors["combine"], float(factors["dc"]), bool(factors["wrinkles"])).pose(state)
    # The thread's context is made current for the GL work: the calling thread may have drawn in
    # another context since (a test process, an app that renders beside the batch), and moderngl
    # calls whichever context is current. It stays current after (glcontext's EGL exit does not
    # bring the previous one back), so a caller with a context of its own enters it again.
    with _context():
        drawing = _renderer(face, lod, rig.mesh, size, factors["antialias"], factors["iris"], factors["background"])
        preset = default_camera(rig.mesh, drawing.surface.size, factors["view"])
        drawing.drawer.draw(posed, preset, dst=drawing.surface.fbo)     # the drawer turns the view by the head pose
        image = read_image(drawing.surface.fbo, alpha=drawing.alpha)
    camera = head_camera(preset, *posed.head)                       # the view as drawn, for the landmarks
    levels = dict(zip(rig.controls, np.asarray(posed.levels, dtype=float).tolist()))
    points = landmarks.locate(anchors, posed.vertices, rig.mesh.triangles, camera, size)
    mediapipe = {} if mesh_points is None else \
        landmarks.locate(mesh_points, posed.vertices, rig.mesh.triangles, camera, size)
    weights = dict(zip(arkit.names, arkit.weights(state).tolist()))
    return Rendered(image, levels, points, mediapipe, weights)

