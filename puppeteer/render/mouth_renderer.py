"""Draws the inside of the mouth: the cavity behind the lip seam, teeth, gums and tongue.

Geometry comes from ``puppeteer.face.mouth_interior`` (built once per mesh); per frame only the
cavity's vertices change (its rim is the posed seam), and the jaw's rigid motion moves the lower
teeth, lower gums and tongue through a uniform (each vertex says whether it follows the jaw), so
their buffers are static. Three draws: the cavity, the other soft parts, the teeth; lighting is
per vertex (see shaders/mouth.vert). Everything here can only be seen through the mouth opening,
so ``draw`` clips to the screen rectangle of the seam loop: a closed mouth costs a thin strip of
pixels (and shows no teeth), an open one the opening's box.
"""

from __future__ import annotations

import moderngl
import numpy as np

from puppeteer.face.geometry import incidence, vertex_normals
from puppeteer.face.mesh import FaceMesh
from puppeteer.face.mouth_interior import MouthInterior
from puppeteer.face.teeth import Mesh
from puppeteer.render.camera import Camera, gl
from puppeteer.render.lights import Studio, srgb_to_linear
from puppeteer.render.openings import intersect, opening_rects
from puppeteer.render.programs import load_program, set_uniforms

# sRGB colours and wet highlights
MUCOSA = (0.42, 0.13, 0.12)        # cavity walls (deeper: darker by the shader)
INNER_LIP = (0.62, 0.30, 0.30)     # the lips' wet inner side next to the seam
GUM = (0.74, 0.40, 0.40)
TONGUE = (0.66, 0.32, 0.31)
ENAMEL = (0.93, 0.90, 0.82)
NECK = (0.84, 0.76, 0.60)
EDGE = (0.74, 0.78, 0.82)
GLOSS = {"mucosa": 0.25, "gum": 0.6, "tongue": 0.8}
REACH = 2.2                        # cm behind the opening over which the light dies away
MIN_OPENING = 0.08                 # cm: lips parted less than this show no teeth
SOLID_DEPTH = 0.07                 # "depth" of gums and tongue: past the rim colour, not darkened
LANDMARKS = ("mouth_corner_right", "mouth_corner_left", "upper_lip_inner", "lower_lip_inner",
             "jaw_pivot_right", "jaw_pivot_left")


def has_mouth(mesh: FaceMesh) -> bool:
    """Whether the mesh names what the mouth needs (corner, lip and pivot landmarks, lips)."""
    lips = mesh.subregions.get("upper_lip")
    return all(n in mesh.landmarks for n in LANDMARKS) and lips is not None and bool(lips.any())


def _soft_rows(mesh: Mesh, albedo, gloss: float, jaw: float) -> np.ndarray:
    """(V, 12) position, normal, depth, albedo, gloss, jaw flag of a gum or tongue mesh."""
    n = len(mesh.positions)
    return np.c_[mesh.positions, mesh.normals, np.full(n, SOLID_DEPTH), np.tile(srgb_to_linear(albedo), (n, 1)),
                 np.full(n, gloss), np.full(n, jaw)]


def _joined(parts: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """Rows and triangles of several meshes in one buffer."""
    offsets = np.cumsum([0] + [len(rows) for rows, _ in parts])
    return (np.vstack([rows for rows, _ in parts]).astype(np.float32),
            np.vstack([tris + o for (_, tris), o in zip(parts, offsets)]).astype(np.int32))


class MouthRenderer:
    """Cavity (dynamic), gums and tongue, teeth (static, the lower ones moved by the jaw)."""

    SOFT = "3f 3f 1f 3f 1f 1f"
    SOFT_NAMES = ("in_position", "in_normal", "in_depth", "in_albedo", "in_gloss", "in_jaw")

    def __init__(self, ctx: moderngl.Context, mesh: FaceMesh, studio: Studio | None = None,
                 interior: MouthInterior | None = None) -> None:
        self.ctx = ctx
        self.studio = studio or Studio()
        self.interior = it = interior or MouthInterior(mesh)
        self.soft = load_program(ctx, "mouth.vert", "mouth.frag")
        self.enamel = load_program(ctx, "teeth.vert", "teeth.frag")
        self._buffers: list = []
        # the cavity: positions and normals rewritten every frame, the rest of its rows fixed
        n = len(it.depth)
        self._incidence = incidence(n, it.triangles)
        self._cavity = np.zeros((n, 12), dtype=np.float32)
        self._cavity[:, 6] = it.depth
        self._cavity[:, 7:10] = srgb_to_linear(MUCOSA)
        self._cavity[:, 10] = GLOSS["mucosa"]
        self.cavity_vbo = ctx.buffer(reserve=self._cavity.nbytes, dynamic=True)
        self.cavity_vao = self._vao(self.soft, self.cavity_vbo, it.triangles, self.SOFT, self.SOFT_NAMES)
        rows, tris = _joined([(_soft_rows(it.upper_gums, GUM, GLOSS["gum"], 0.0), it.upper_gums.triangles),
                              (_soft_rows(it.lower_gums, GUM, GLOSS["gum"], 1.0), it.lower_gums.triangles),
                              (_soft_rows(it.tongue, TONGUE, GLOSS["tongue"], 1.0), it.tongue.triangles)])
        self.solid_vao = self._vao(self.soft, ctx.buffer(rows.tobytes()), tris, self.SOFT, self.SOFT_NAMES)
        rows, tris = _joined([(np.c_[t.positions, t.normals, t.shade, np.full(len(t.shade), jaw)], t.triangles)
                              for t, jaw in ((it.upper_teeth, 0.0), (it.lower_teeth, 1.0))])
        self.teeth_vao = self._vao(self.enamel, ctx.buffer(rows.tobytes()), tris, "3f 3f 1f 1f",
                                   ("in_position", "in_normal", "in_shade", "in_jaw"))
        self.open_z = float(it.frame.middle_z)
        set_uniforms(self.soft, u_reach=REACH * it.scale, u_rim_albedo=srgb_to_linear(INNER_LIP))
        set_uniforms(self.enamel, u_reach=REACH * it.scale, u_enamel=srgb_to_linear(ENAMEL),
                     u_neck=srgb_to_linear(NECK), u_edge=srgb_to_linear(EDGE),
                     u_bounce=tuple(0.35 * c for c in srgb_to_linear(INNER_LIP)))
        self.rim_positions = np.asarray(mesh.vertices, dtype=np.float64)[it.rim]
        self._rest_rim_z = float(self.rim_positions[:, 2].mean())
        self._camera_key: tuple | None = None
        self.update(mesh.vertices, None)

    def _vao(self, program, vbo, triangles, layout, names) -> moderngl.VertexArray:
        ibo = self.ctx.buffer(np.ascontiguousarray(triangles, dtype=np.int32).tobytes())
        self._buffers += [vbo, ibo]
        return self.ctx.vertex_array(program, [(vbo, layout, *names)], index_buffer=ibo, index_element_size=4)

    def update(self, vertices: np.ndarray, rigid: dict[str, np.ndarray] | None) -> None:
        """This frame's posed face vertices (N, 3) and rigid parts (``FaceRig.rigid``)."""
        jaw = np.asarray(rigid["jaw"], dtype=np.float64) if rigid and "jaw" in rigid else np.eye(4)
        points = self.interior.cavity(vertices, self.interior.jaw_angle(rigid))
        self._cavity[:, :3] = points
        self._cavity[:, 3:6] = vertex_normals(points, self.interior.triangles, self._incidence)
        self.cavity_vbo.write(self._cavity)
        self.rim_positions = points[:len(self.interior.rim)]
        # lips pushed forwards (a pucker) move the opening, and the light's way in, forwards
        forward = max(float(self.rim_positions[:, 2].mean()) - self._rest_rim_z, 0.0)
        for program in (self.soft, self.enamel):
            set_uniforms(program, u_jaw=gl(jaw), u_open_z=self.open_z + forward)

    def opening(self) -> float:
        """Mean height (cm) of the mouth opening in the front plane: its area over its width."""
        x, y = self.rim_positions[:, 0], self.rim_positions[:, 1]
        area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))
        return area / max(float(x.max() - x.min()), 1e-6)

    def _set_camera(self, camera: Camera) -> None:
        """Camera uniforms, recomputed only when the camera moved (most frames it does not)."""
        key = (tuple(camera.target), camera.distance, camera.azimuth, camera.elevation,
               camera.fov_y, camera.aspect, camera.radius)
        if key != self._camera_key:
            uniforms = dict(u_view_proj=gl(camera.view_projection()), **self.studio.uniforms(camera))
            set_uniforms(self.soft, **uniforms)
            set_uniforms(self.enamel, **uniforms)
            self._camera_key = key

    def draw(self, camera: Camera, fbo: moderngl.Framebuffer) -> None:
        """Draw the inside of the mouth into ``fbo`` where the opening can show it.

        Through lips parted by less than ``MIN_OPENING`` (closed lips, their rest parting) a
        mouth shows only its dark inside, so teeth, gums and tongue are not drawn then.
        """
        rects = opening_rects(camera, self.rim_positions, [np.arange(len(self.rim_positions))], fbo.size)
        outer = fbo.scissor
        clipped = (intersect(rects[0], outer) if outer is not None else rects[0]) if rects else None
        if clipped is None:
            return
        fbo.use()
        self._set_camera(camera)
        fbo.scissor = clipped
        self.ctx.enable(moderngl.DEPTH_TEST)
        try:
            if self.opening() >= MIN_OPENING:
                self.ctx.enable(moderngl.CULL_FACE)
                self.ctx.cull_face = "back"
                self.teeth_vao.render(moderngl.TRIANGLES)      # the nearest first: the cavity's
                self.solid_vao.render(moderngl.TRIANGLES)      # fragments behind them are skipped
            self.ctx.disable(moderngl.CULL_FACE)
            self.cavity_vao.render(moderngl.TRIANGLES)
        finally:
            self.ctx.disable(moderngl.CULL_FACE)
            fbo.scissor = outer

    def release(self) -> None:
        for obj in (self.cavity_vao, self.solid_vao, self.teeth_vao, *self._buffers, self.soft, self.enamel):
            obj.release()
