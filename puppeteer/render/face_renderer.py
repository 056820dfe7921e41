"""Draws the face mesh with the skin shader.

The triangles (an index buffer) and the static per-vertex tint (the mesh's lip and brow weights
plus the flush of ``complexion.py``) are uploaded once; each frame ``update`` writes the
solver's vertices, normals and wrinkle facet weights into one dynamic float32 buffer,
interleaved so the upload is a single write. The facet weight (0 almost everywhere) tells
skin.frag to shade a wrinkle's inner foot with its triangle's own normal (paper 4,
puppeteer/face/wrinkles.py). That relighting is a separate program (skin.frag with WRINKLES):
llvmpipe pays for a per-pixel branch on every pixel whether taken or not, which made it a third
of the cost of a frame. ``update`` orders the index buffer plain triangles first, then those with
a facet weight at a corner (a few hundred of 5,288 while a wrinkle shows, rewritten only when that
set changes), and ``draw`` gives each range its program: the same pixels, the branch paid only
where it can be taken.

The inside of the head, seen through the mouth and eye openings, must show as a dark mouth
interior and never as the background; back faces are painted that way (``gl_FrontFacing``).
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
WRAP = (0.32, 0.14, 0.09)       # red light wraps furthest into the shadow
ROUGHNESS = 0.5                 # GGX roughness: a broad, soft sheen
SPECULAR = 1.0                  # specular strength (skin's F0 0.028 is in the shader)
RIM = 0.35
# skin.frag relights a pixel whose interpolated facet weight exceeds 0.002; a triangle whose
# corners all stay below half that cannot have such a pixel (the interpolation is a convex mix).
WRINKLE_CORNER = 0.001


class FaceRenderer:
    """The face mesh on the GPU: static triangles and tint, dynamic positions and normals."""

    def __init__(self, ctx: moderngl.Context, mesh: FaceMesh, studio: Studio | None = None) -> None:
        self.ctx = ctx
        self.studio = studio or Studio()
        self.n_vertices = mesh.n_vertices
        self.triangles = np.asarray(mesh.triangles)
        self.loops = boundary_loops(self.triangles, self.n_vertices)
        self._incidence = None
        self.program = load_program(ctx, "skin.vert", "skin.frag", defines=("WRINKLES",))
        self.plain = load_program(ctx, "skin.vert", "skin.frag")
        self._dynamic = np.zeros((self.n_vertices, 7), dtype=np.float32)
        self.vbo = ctx.buffer(reserve=self._dynamic.nbytes, dynamic=True)
        tint = np.asarray(mesh.tint, dtype=np.float32).reshape(self.n_vertices, 3)
        flush = flush_weights(mesh.vertices, mesh.landmarks)
        self.tint = ctx.buffer(np.ascontiguousarray(np.c_[tint, flush], dtype=np.float32).tobytes())
        self.ibo = ctx.buffer(np.ascontiguousarray(self.triangles, dtype=np.int32).tobytes(), dynamic=True)
        self._wrinkled = np.zeros(len(self.triangles), dtype=bool)   # triangles at the ibo's end
        self.n_plain = len(self.triangles)
        self.vao = ctx.vertex_array(
            self.program,
            [(self.vbo, "3f 3f 1f", "in_position", "in_normal", "in_facet"), (self.tint, "4f", "in_tint")],
            index_buffer=self.ibo, index_element_size=4)
        # the plain program never reads the facet weight, so the compiler drops that attribute
        facet = "1f" if "in_facet" in self.plain else "4x"
        self.plain_vao = ctx.vertex_array(
            self.plain,
            [(self.vbo, f"3f 3f {facet}", "in_position", "in_normal", *(["in_facet"] if facet == "1f" else [])),
             (self.tint, "4f", "in_tint")],
            index_buffer=self.ibo, index_element_size=4)
        self.interior = load_program(ctx, "interior.vert", "interior.frag")
        self.interior_vao = ctx.vertex_array(
            self.interior, [(self.vbo, "3f 3f 4x", "in_position", "in_normal")],
            index_buffer=self.ibo, index_element_size=4)
        set_uniforms(self.interior, u_interior=srgb_to_linear(INTERIOR))
        for program in (self.program, self.plain):
            set_uniforms(program,
                         u_skin=srgb_to_linear(SKIN), u_flush=srgb_to_linear(FLUSH),
                         u_lip=srgb_to_linear(LIP),
                         u_brow=srgb_to_linear(BROW), u_interior=srgb_to_linear(INTERIOR),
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
        self._order(facets)
        self.vertices = vertices
        self.lo, self.hi = vertices.min(axis=0), vertices.max(axis=0)

    def _order(self, facets: np.ndarray | None) -> None:
        """Index buffer: plain triangles first (their order kept), those with a wrinkle corner last."""
        if facets is None:
            wrinkled = np.zeros(len(self.triangles), dtype=bool)
        else:
            wrinkled = (np.asarray(facets)[self.triangles] > WRINKLE_CORNER).any(axis=1)
        if np.array_equal(wrinkled, self._wrinkled):
            return
        self._wrinkled = wrinkled
        self.n_plain = int(len(wrinkled) - wrinkled.sum())
        ordered = np.concatenate([self.triangles[~wrinkled], self.triangles[wrinkled]])
        self.ibo.write(np.ascontiguousarray(ordered, dtype=np.int32))

    def draw(self, camera: Camera, fbo: moderngl.Framebuffer) -> None:
        """Draw the skin into ``fbo``: front faces, then back faces where openings show them.

        Depth testing is on; the framebuffer's scissor box (if any) is kept and restored.
        """
        fbo.use()
        lights = dict(u_view_proj=gl(camera.view_projection()), **self.studio.uniforms(camera))
        set_uniforms(self.plain, **lights)
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.ctx.front_face = "ccw"
        self.ctx.cull_face = "back"
        if self.n_plain:
            self.plain_vao.render(moderngl.TRIANGLES, vertices=3 * self.n_plain)
        wrinkled = len(self.triangles) - self.n_plain
        if wrinkled:
            set_uniforms(self.program, **lights)
            self.vao.render(moderngl.TRIANGLES, vertices=3 * wrinkled, first=3 * self.n_plain)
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
        for obj in (self.vao, self.plain_vao, self.interior_vao, self.vbo, self.tint, self.ibo,
                    self.program, self.plain, self.interior):
            obj.release()
