"""Draws the face mesh with the skin shader.

The triangles (an index buffer) and the static per-vertex tint (the mesh's lip and brow weights
plus the flush of ``complexion.py``) are uploaded once; each frame ``update`` writes the
solver's vertices, normals and wrinkle facet weights into one dynamic float32 buffer,
interleaved so the upload is a single write. The facet weight (0 almost everywhere) tells
skin.frag to shade a wrinkle's inner foot with its triangle's own normal (paper 4,
puppeteer/face/wrinkles.py).

The inside of the head, seen through the mouth and eye openings, must show as a dark mouth
interior and never as the background; back faces are painted that way (``gl_FrontFacing``).
Seen through an eye opening the inside is painted pink instead (``eye_centres``): the eye opening is
longer than the eyeball is wide, and at the inner canthus, where a real eye has the caruncle,
the inside showed as a dark wedge past the eyeball, most of all from three-quarter views.
Drawing every back face costs as much as drawing the skin again, and a closed head shows them
only through its openings, so ``draw`` makes two passes: the front faces everywhere, then the
back faces, with the cheap interior program, inside the screen rectangles of the openings
(``openings.py``). The picture is the one culling off gives (the skin program shades back faces
the same way, should anyone draw it so); for an open mesh (a mask) the rectangle of its outline
covers it, so only a closed head gets cheaper.
"""

from __future__ import annotations

import moderngl
import numpy as np

from puppeteer.face.geometry import incidence, vertex_normals
from puppeteer.face.mesh import FaceMesh
from puppeteer.render.camera import Camera, gl
from puppeteer.render.complexion import flush_weights
from puppeteer.render.lights import Studio, srgb_to_linear
from puppeteer.render.openings import boundary_loops, intersect, merge_rects, opening_rects
from puppeteer.render.programs import load_program, set_uniforms

# Skin look, in sRGB (converted to linear for the shader). A light-medium skin tone.
SKIN = (0.80, 0.62, 0.54)
FLUSH = (0.78, 0.50, 0.46)      # the redder tone of cheeks, nose and ears (complexion.py)
LIP = (0.72, 0.42, 0.42)
BROW = (0.30, 0.22, 0.17)
INTERIOR = (0.20, 0.07, 0.06)
CARUNCLE = (0.74, 0.44, 0.43)   # the pink of the inner canthus and the conjunctiva
WRAP = (0.32, 0.14, 0.09)       # red light wraps furthest into the shadow
ROUGHNESS = 0.5                 # GGX roughness: a broad, soft sheen
SPECULAR = 1.0                  # specular strength (skin's F0 0.028 is in the shader)
RIM = 0.35


def eye_centres(landmarks: dict) -> tuple[tuple[float, float, float], ...]:
    """The two eye centres for interior.frag, or points far away for a mesh without eyes.

    Where the inside of the head is seen along a ray passing near an eye centre, it is seen
    through that eye's opening, and interior.frag paints it the pink of the caruncle and the
    conjunctiva rather than the mouth's dark interior.
    """
    far = (0.0, 0.0, 1.0e6)
    return tuple(tuple(float(c) for c in landmarks[f"eye_{side}_center"]) if f"eye_{side}_center" in landmarks
                 else far for side in ("right", "left"))


class FaceRenderer:
    """The face mesh on the GPU: static triangles and tint, dynamic positions and normals."""

    def __init__(self, ctx: moderngl.Context, mesh: FaceMesh, studio: Studio | None = None) -> None:
        self.ctx = ctx
        self.studio = studio or Studio()
        self.n_vertices = mesh.n_vertices
        self.triangles = np.asarray(mesh.triangles)
        self.loops = boundary_loops(self.triangles, self.n_vertices)
        self._incidence = None
        self.program = load_program(ctx, "skin.vert", "skin.frag")
        self._dynamic = np.zeros((self.n_vertices, 7), dtype=np.float32)
        self.vbo = ctx.buffer(reserve=self._dynamic.nbytes, dynamic=True)
        tint = np.asarray(mesh.tint, dtype=np.float32).reshape(self.n_vertices, 3)
        flush = flush_weights(mesh.vertices, mesh.landmarks)
        self.tint = ctx.buffer(np.ascontiguousarray(np.c_[tint, flush], dtype=np.float32).tobytes())
        self.ibo = ctx.buffer(np.ascontiguousarray(self.triangles, dtype=np.int32).tobytes())
        self.vao = ctx.vertex_array(
            self.program,
            [(self.vbo, "3f 3f 1f", "in_position", "in_normal", "in_facet"), (self.tint, "4f", "in_tint")],
            index_buffer=self.ibo, index_element_size=4)
        self.interior = load_program(ctx, "interior.vert", "interior.frag")
        self.interior_vao = ctx.vertex_array(
            self.interior, [(self.vbo, "3f 3f 4x", "in_position", "in_normal")],
            index_buffer=self.ibo, index_element_size=4)
        right, left = eye_centres(mesh.landmarks)
        set_uniforms(self.interior, u_interior=srgb_to_linear(INTERIOR), u_caruncle=srgb_to_linear(CARUNCLE),
                     u_eye_right=right, u_eye_left=left)
        set_uniforms(self.program,
                     u_skin=srgb_to_linear(SKIN), u_flush=srgb_to_linear(FLUSH),
                     u_lip=srgb_to_linear(LIP),
                     u_brow=srgb_to_linear(BROW), u_interior=srgb_to_linear(INTERIOR),
                     u_caruncle=srgb_to_linear(CARUNCLE), u_eye_right=right, u_eye_left=left,
                     u_wrap=WRAP, u_roughness=ROUGHNESS, u_specular=SPECULAR, u_rim=RIM)
        self.vertices = np.asarray(mesh.vertices, dtype=np.float64)
        self.lo = self.hi = None
        self.update(mesh.vertices, None)

    def update(self, vertices: np.ndarray, normals: np.ndarray | None,
               facets: np.ndarray | None = None) -> None:
        """Upload this frame's (N, 3) vertices, unit normals (computed here if None) and (N,)
        facet weights in 0..1 (none if None)."""
        vertices = np.asarray(vertices)
        if vertices.shape != (self.n_vertices, 3):
            raise ValueError(f"vertices must be ({self.n_vertices}, 3), got {vertices.shape}")
        if normals is None:
            normals = self._normals(vertices)
        self._dynamic[:, :3] = vertices
        self._dynamic[:, 3:6] = normals
        self._dynamic[:, 6] = 0.0 if facets is None else facets
        self.vbo.write(self._dynamic)
        self.vertices = vertices
        self.lo, self.hi = vertices.min(axis=0), vertices.max(axis=0)

    def draw(self, camera: Camera, fbo: moderngl.Framebuffer) -> None:
        """Draw the skin into ``fbo``: front faces, then back faces where openings show them.

        Depth testing is on; the framebuffer's scissor box (if any) is kept and restored.
        """
        fbo.use()
        set_uniforms(self.program, u_view_proj=gl(camera.view_projection()),
                     **self.studio.uniforms(camera))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.ctx.front_face = "ccw"
        self.ctx.cull_face = "back"
        self.vao.render(moderngl.TRIANGLES)
        self.ctx.cull_face = "front"
        set_uniforms(self.interior, u_view_proj=gl(camera.view_projection()),
                     u_camera_pos=tuple(camera.position))
        outer = fbo.scissor
        try:
            for rect in merge_rects(opening_rects(camera, self.vertices, self.loops, fbo.size)):
                clipped = intersect(rect, outer)
                if clipped is not None:
                    fbo.scissor = clipped
                    self.interior_vao.render(moderngl.TRIANGLES)
        finally:
            fbo.scissor = outer
            self.ctx.cull_face = "back"
            self.ctx.disable(moderngl.CULL_FACE)

    def _normals(self, vertices: np.ndarray) -> np.ndarray:
        """Vertex normals for callers that only have positions (incidence matrix cached)."""
        if self._incidence is None:
            self._incidence = incidence(self.n_vertices, self.triangles)
        return vertex_normals(np.asarray(vertices, np.float64), self.triangles, self._incidence)

    def release(self) -> None:
        for obj in (self.vao, self.interior_vao, self.vbo, self.tint, self.ibo, self.program,
                    self.interior):
            obj.release()
