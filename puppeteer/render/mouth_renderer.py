"""Draws the inside of the mouth: the cavity behind the lip seam, teeth, gums and tongue.

Geometry comes from ``puppeteer.face.mouth_interior`` (built once per mesh); per frame only the
cavity's vertices change (its rim is the posed seam) and the jaw's rigid motion moves the lower
teeth, lower gums and tongue (a uniform, so their buffers are static). Everything here can
only be seen through the mouth opening, so ``draw`` clips to the screen rectangle of the seam
loop (projected rim; the opening's own rule from ``openings.py``): a closed mouth costs a thin
strip of pixels, an open one the opening's box.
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

# sRGB colours
MUCOSA = (0.42, 0.13, 0.12)        # cavity walls (deeper: darker by the shader)
INNER_LIP = (0.62, 0.30, 0.30)     # the lips' wet inner side next to the seam
GUM = (0.74, 0.40, 0.40)
TONGUE = (0.66, 0.32, 0.31)
ENAMEL = (0.93, 0.90, 0.82)
NECK = (0.84, 0.76, 0.60)
EDGE = (0.74, 0.78, 0.82)
REACH = 2.2                        # cm behind the opening over which the light dies away
MIN_OPENING = 0.08                 # cm: lips parted less than this show no teeth
LANDMARKS = ("mouth_corner_right", "mouth_corner_left", "upper_lip_inner", "lower_lip_inner",
             "jaw_pivot_right", "jaw_pivot_left")


def has_mouth(mesh: FaceMesh) -> bool:
    """Whether the mesh names what the mouth needs (corner, lip and pivot landmarks, lips)."""
    lips = mesh.subregions.get("upper_lip")
    return all(n in mesh.landmarks for n in LANDMARKS) and lips is not None and bool(lips.any())


class _Part:
    """One static mesh on the GPU with its program's vertex array."""

    def __init__(self, ctx: moderngl.Context, program: moderngl.Program, mesh: Mesh, extra: str) -> None:
        data = np.c_[mesh.positions, mesh.normals, mesh.shade].astype(np.float32)
        self.vbo = ctx.buffer(np.ascontiguousarray(data).tobytes())
        self.ibo = ctx.buffer(np.ascontiguousarray(mesh.triangles, dtype=np.int32).tobytes())
        self.vao = ctx.vertex_array(program, [(self.vbo, "3f 3f 1f", "in_position", "in_normal", extra)],
                                    index_buffer=self.ibo, index_element_size=4)

    def release(self) -> None:
        for obj in (self.vao, self.vbo, self.ibo):
            obj.release()


class MouthRenderer:
    """Cavity (dynamic), teeth, gums and tongue (static, moved by uniforms) of one mesh."""

    def __init__(self, ctx: moderngl.Context, mesh: FaceMesh, studio: Studio | None = None,
                 interior: MouthInterior | None = None) -> None:
        self.ctx = ctx
        self.studio = studio or Studio()
        self.interior = interior or MouthInterior(mesh)
        self.soft = load_program(ctx, "mouth.vert", "mouth.frag")
        self.enamel = load_program(ctx, "teeth.vert", "teeth.frag")
        it = self.interior
        self.n_cavity = len(it.depth)
        self._cavity_tris = it.triangles
        self._incidence = incidence(self.n_cavity, it.triangles)
        self._dynamic = np.zeros((self.n_cavity, 7), dtype=np.float32)
        self._dynamic[:, 6] = it.depth
        self.cavity_vbo = ctx.buffer(reserve=self._dynamic.nbytes, dynamic=True)
        self.cavity_ibo = ctx.buffer(np.ascontiguousarray(it.triangles).tobytes())
        self.cavity_vao = ctx.vertex_array(
            self.soft, [(self.cavity_vbo, "3f 3f 1f", "in_position", "in_normal", "in_depth")],
            index_buffer=self.cavity_ibo, index_element_size=4)
        self.parts = {
            "upper_gums": _Part(ctx, self.soft, it.upper_gums, "in_depth"),
            "lower_gums": _Part(ctx, self.soft, it.lower_gums, "in_depth"),
            "tongue": _Part(ctx, self.soft, it.tongue, "in_depth"),
            "upper_teeth": _Part(ctx, self.enamel, it.upper_teeth, "in_shade"),
            "lower_teeth": _Part(ctx, self.enamel, it.lower_teeth, "in_shade"),
        }
        self.open_z = float(it.frame.middle_z)
        set_uniforms(self.soft, u_open_z=self.open_z, u_reach=REACH * it.scale)
        set_uniforms(self.enamel, u_open_z=self.open_z, u_reach=REACH * it.scale,
                     u_enamel=srgb_to_linear(ENAMEL), u_neck=srgb_to_linear(NECK),
                     u_edge=srgb_to_linear(EDGE), u_bounce=tuple(0.35 * c for c in srgb_to_linear(INNER_LIP)))
        self.rim_positions = np.asarray(mesh.vertices, dtype=np.float64)[it.rim]
        self._rest_rim_z = float(self.rim_positions[:, 2].mean())
        self.jaw = np.eye(4)
        self.update(mesh.vertices, None)

    def update(self, vertices: np.ndarray, rigid: dict[str, np.ndarray] | None) -> None:
        """This frame's posed face vertices (N, 3) and rigid parts (``FaceRig.rigid``)."""
        self.jaw = np.asarray(rigid["jaw"], dtype=np.float64) if rigid and "jaw" in rigid else np.eye(4)
        points = self.interior.cavity(vertices, self.interior.jaw_angle(rigid))
        normals = vertex_normals(points, self._cavity_tris, self._incidence)
        self._dynamic[:, :3] = points
        self._dynamic[:, 3:6] = normals
        self.cavity_vbo.write(self._dynamic)
        self.rim_positions = points[:len(self.interior.rim)]
        # lips pushed forwards (a pucker) move the opening, and the light's way in, forwards
        forward = max(float(self.rim_positions[:, 2].mean()) - self._rest_rim_z, 0.0)
        set_uniforms(self.soft, u_open_z=self.open_z + forward)
        set_uniforms(self.enamel, u_open_z=self.open_z + forward)

    def opening(self) -> float:
        """Mean height (cm) of the mouth opening in the front plane: its area over its width."""
        x, y = self.rim_positions[:, 0], self.rim_positions[:, 1]
        area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))
        return area / max(float(x.max() - x.min()), 1e-6)

    def draw(self, camera: Camera, fbo: moderngl.Framebuffer) -> None:
        """Draw the inside of the mouth into ``fbo`` where the opening can show it.

        Through lips parted by less than ``MIN_OPENING`` (closed lips, their rest parting) a
        mouth shows only its dark inside, so teeth, gums and tongue are not drawn then.
        """
        rects = opening_rects(camera, self.rim_positions, [np.arange(len(self.rim_positions))], fbo.size)
        outer = fbo.scissor
        clipped = intersect(rects[0], outer) if rects and outer is not None else (rects[0] if rects else None)
        if clipped is None:
            return
        inside = self.opening() >= MIN_OPENING
        fbo.use()
        uniforms = dict(u_view_proj=gl(camera.view_projection()), **self.studio.uniforms(camera))
        set_uniforms(self.soft, **uniforms)
        set_uniforms(self.enamel, **uniforms)
        fbo.scissor = clipped
        self.ctx.enable(moderngl.DEPTH_TEST)
        try:
            self.ctx.disable(moderngl.CULL_FACE)
            self._soft(gl(np.eye(4)), MUCOSA, INNER_LIP, 0.25)
            self.cavity_vao.render(moderngl.TRIANGLES)
            if not inside:
                return
            self.ctx.enable(moderngl.CULL_FACE)
            self.ctx.cull_face = "back"
            jaw = gl(self.jaw)
            self._soft(gl(np.eye(4)), GUM, GUM, 0.6)
            self.parts["upper_gums"].vao.render(moderngl.TRIANGLES)
            self._soft(jaw, GUM, GUM, 0.6)
            self.parts["lower_gums"].vao.render(moderngl.TRIANGLES)
            self._soft(jaw, TONGUE, TONGUE, 0.8)
            self.parts["tongue"].vao.render(moderngl.TRIANGLES)
            set_uniforms(self.enamel, u_model=gl(np.eye(4)))
            self.parts["upper_teeth"].vao.render(moderngl.TRIANGLES)
            set_uniforms(self.enamel, u_model=jaw)
            self.parts["lower_teeth"].vao.render(moderngl.TRIANGLES)
        finally:
            self.ctx.disable(moderngl.CULL_FACE)
            fbo.scissor = outer

    def _soft(self, model: bytes, albedo, rim, gloss: float) -> None:
        set_uniforms(self.soft, u_model=model, u_albedo=srgb_to_linear(albedo),
                     u_rim_albedo=srgb_to_linear(rim), u_gloss=gloss)

    def release(self) -> None:
        for part in self.parts.values():
            part.release()
        for obj in (self.cavity_vao, self.cavity_vbo, self.cavity_ibo, self.soft, self.enamel):
            obj.release()
