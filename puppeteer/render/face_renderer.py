"""Draws the face mesh with the skin shader.

The triangles (an index buffer) and the static per-vertex tint (the mesh's lip and brow weights
plus the flush of ``complexion.py``) are uploaded once; each frame ``update`` writes the
solver's vertices, normals and wrinkle facet weights into one dynamic float32 buffer,
interleaved so the upload is a single write. The facet weight (0 almost everywhere) tells
skin.frag to shade a wrinkle's inner foot with its triangle's own normal (paper 4,
puppeteer/face/wrinkles.py). That relighting is a separate program (skin.frag with WRINKLES):
llvmpipe pays for a per-pixel branch on every pixel whether taken or not, which made it a third
of the cost of a frame. ``update`` orders the index buffer plain triangles first, then those with
a facet weight at a corner (a few hundred of 5,372 while a wrinkle shows, rewritten only when that
set changes), and ``draw`` gives each range its program: the same pixels, the branch paid only
where it can be taken. Likewise the brow band (a sine pattern and a smoothstep per pixel): the
triangles it cannot reach (5,036 of 5,372, ``browless_triangles``) come first in the buffer and
are drawn with skin.frag's NO_BROW variant.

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

from typing import Any

import moderngl
import numpy as np

from puppeteer.face.geometry import incidence, vertex_normals
from puppeteer.face.mesh import FaceMesh
from puppeteer.face.outline import OutlineRefinement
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
# skin.frag relights a pixel whose interpolated facet weight exceeds 0.002; a triangle whose
# corners all stay below half that cannot have such a pixel (the interpolation is a convex mix).
WRINKLE_CORNER = 0.001


def browless_triangles(tint: np.ndarray, triangles: np.ndarray, margin: float = 1.05) -> np.ndarray:
    """(M,) True for triangles no pixel of the brow band can fall in: skin.frag draws brow where
    the interpolated brow coordinates (tint columns 1, 2) have length < 1, and a convex mix of
    corners whose "across" is >= 1 (or <= -1) or whose "beyond" is >= 1 keeps that, so length >= 1."""
    across, beyond = tint[triangles, 1], tint[triangles, 2]
    return ((across >= margin).all(axis=1) | (across <= -margin).all(axis=1)
            | (beyond >= margin).all(axis=1))


def brow_strands(vertices: np.ndarray, landmarks: dict) -> np.ndarray:
    """(N,) weight of the brow's strands (brow_hair.glsl): 1, but 0 on the lash lines.

    The lash lines along the lid margins are drawn by the same brow coordinates (head/regions.py
    lash_tint) and must stay plain dark lines; they lie within 1.45 cm of an eye centre in the
    front plane (the canthi 1.3 cm, the lash ring 0.11 cm beyond), the brows' lower edge 1.85 cm
    above it and more, so the weight rises between 1.5 and 1.7 cm. A mesh without eye landmarks
    has no lash lines: strands everywhere.
    """
    xy = np.asarray(vertices)[:, :2]
    near = np.full(len(xy), np.inf)
    for side in ("right", "left"):
        if f"eye_{side}_center" in landmarks:
            near = np.minimum(near, np.linalg.norm(xy - np.asarray(landmarks[f"eye_{side}_center"])[:2], axis=1))
    return np.clip((near - 1.5) / 0.2, 0.0, 1.0)


def eye_centres(landmarks: dict) -> tuple[tuple[float, float, float], ...]:
    """The two eye centres for interior.frag, or points far away for a mesh without eyes.

    Where the inside of the head is seen along a ray passing near an eye centre, it is seen
    through that eye's opening, and interior.frag paints it the pink of the caruncle and the
    conjunctiva rather than the mouth's dark interior.
    """
    far = (0.0, 0.0, 1.0e6)
    def centre(side: str) -> tuple[float, float, float]:
        if f"eye_{side}_center" not in landmarks:
            return far
        x, y, z = (float(c) for c in landmarks[f"eye_{side}_center"])
        return x, y, z
    return centre("right"), centre("left")


class FaceRenderer:
    """The face mesh on the GPU: static triangles and tint, dynamic positions and normals."""

    def __init__(self, ctx: moderngl.Context, mesh: FaceMesh, studio: Studio | None = None) -> None:
        self.ctx = ctx
        self.studio = studio or Studio()
        self.n_vertices = mesh.n_vertices
        self.mesh_triangles = np.asarray(mesh.triangles)
        self.loops = boundary_loops(self.mesh_triangles, self.n_vertices)
        # the drawn surface: the mesh with its long edges split on its surface (face/outline.py)
        self.outline = OutlineRefinement.of_mesh(mesh)
        self.triangles: Any = self.outline.triangles
        self._incidence: Any = None
        self.program = load_program(ctx, "skin.vert", "skin.frag", defines=("WRINKLES",))
        self.plain = load_program(ctx, "skin.vert", "skin.frag")
        self.browless = load_program(ctx, "skin.vert", "skin.frag", defines=("NO_BROW",))
        self._dynamic = np.zeros((self.outline.n_vertices, 7), dtype=np.float32)
        self.vbo = ctx.buffer(reserve=self._dynamic.nbytes, dynamic=True)
        tint = np.asarray(mesh.tint, dtype=np.float32).reshape(self.n_vertices, 3)
        flush = flush_weights(mesh.vertices, mesh.landmarks)
        rest = np.c_[np.asarray(mesh.vertices)[:, :2], brow_strands(mesh.vertices, mesh.landmarks)]
        tint = self.outline.interpolate(np.c_[tint, flush, rest].astype(np.float32))
        self.tint = ctx.buffer(np.ascontiguousarray(tint, dtype=np.float32).tobytes())
        self.ibo = ctx.buffer(np.ascontiguousarray(self.triangles, dtype=np.int32).tobytes(), dynamic=True)
        self._no_brow = browless_triangles(tint[:, :3], self.triangles)
        self._wrinkled: np.ndarray | None = None
        self.n_browless = self.n_plain = 0      # the ibo's ranges: browless, plain, wrinkled
        self.vao = self._vertex_array(self.program)
        self.plain_vao = self._vertex_array(self.plain)
        self.browless_vao = self._vertex_array(self.browless)
        self.interior = load_program(ctx, "interior.vert", "interior.frag")
        self.interior_vao = ctx.vertex_array(
            self.interior, [(self.vbo, "3f 3f 4x", "in_position", "in_normal")],
            index_buffer=self.ibo, index_element_size=4)
        right, left = eye_centres(mesh.landmarks)
        set_uniforms(self.interior, u_interior=srgb_to_linear(INTERIOR), u_caruncle=srgb_to_linear(CARUNCLE),
                     u_eye_right=right, u_eye_left=left)
        for program in (self.program, self.plain, self.browless):
            set_uniforms(program,
                         u_skin=srgb_to_linear(SKIN), u_flush=srgb_to_linear(FLUSH),
                         u_lip=srgb_to_linear(LIP),
                         u_brow=srgb_to_linear(BROW), u_interior=srgb_to_linear(INTERIOR),
                         u_caruncle=srgb_to_linear(CARUNCLE), u_eye_right=right, u_eye_left=left,
                         u_wrap=WRAP, u_roughness=ROUGHNESS, u_specular=SPECULAR, u_rim=RIM)
        self.vertices = np.asarray(mesh.vertices, dtype=np.float64)
        self.normals: np.ndarray = np.zeros_like(self.vertices)     # this frame's (update())
        self.lo: np.ndarray = self.vertices.min(axis=0)     # (re)computed by update()
        self.hi: np.ndarray = self.vertices.max(axis=0)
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
        self.normals = normals
        drawn, drawn_normals = self.outline.refine(vertices, normals)
        if facets is not None:
            facets = self.outline.interpolate(np.asarray(facets, dtype=np.float32))
        self._dynamic[:, :3] = drawn
        self._dynamic[:, 3:6] = drawn_normals
        self._dynamic[:, 6] = 0.0 if facets is None else facets
        self.vbo.write(self._dynamic)
        self._order(facets)
        self.vertices = vertices
        self.lo, self.hi = drawn.min(axis=0), drawn.max(axis=0)

    def _vertex_array(self, program: moderngl.Program) -> moderngl.VertexArray:
        """The mesh's buffers bound to ``program``'s attributes (a variant that never reads the
        facet weight has that attribute dropped by the compiler: skip its bytes)."""
        facet = ("1f", ["in_facet"]) if "in_facet" in program else ("4x", [])
        rest = ("3f", ["in_rest"]) if "in_rest" in program else ("12x", [])
        return self.ctx.vertex_array(
            program, [(self.vbo, f"3f 3f {facet[0]}", "in_position", "in_normal", *facet[1]),
                      (self.tint, f"4f {rest[0]}", "in_tint", *rest[1])],
            index_buffer=self.ibo, index_element_size=4)

    def _order(self, facets: np.ndarray | None) -> None:
        """Index buffer: browless triangles, then the other plain ones, then those with a wrinkle
        corner (each group in mesh order); rewritten only when the wrinkled set changes."""
        if facets is None:
            wrinkled = np.zeros(len(self.triangles), dtype=bool)
        else:
            wrinkled = (np.asarray(facets)[self.triangles] > WRINKLE_CORNER).any(axis=1)
        if self._wrinkled is not None and np.array_equal(wrinkled, self._wrinkled):
            return
        self._wrinkled = wrinkled
        group = np.where(wrinkled, 2, np.where(self._no_brow, 0, 1))
        self.n_browless = int((group == 0).sum())
        self.n_plain = int((group < 2).sum())
        ordered = self.triangles[np.argsort(group, kind="stable")]
        self.ibo.write(np.ascontiguousarray(ordered, dtype=np.int32))

    def draw(self, camera: Camera, fbo: moderngl.Framebuffer) -> None:
        """Draw the skin into ``fbo``: front faces, then back faces where openings show them.

        Depth testing is on; the framebuffer's scissor box (if any) is kept and restored.
        """
        fbo.use()
        lights = dict(u_view_proj=gl(camera.view_projection()), **self.studio.uniforms(camera))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.ctx.front_face = "ccw"
        self.ctx.cull_face = "back"
        browless = min(self.n_browless, self.n_plain)
        ranges = ((self.browless, self.browless_vao, 0, browless),
                  (self.plain, self.plain_vao, browless, self.n_plain),
                  (self.program, self.vao, self.n_plain, len(self.triangles)))
        for program, vao, first, end in ranges:
            if end > first:
                set_uniforms(program, **lights)
                vao.render(moderngl.TRIANGLES, vertices=3 * (end - first), first=3 * first)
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
            self._incidence = incidence(self.n_vertices, self.mesh_triangles)
        return vertex_normals(np.asarray(vertices, np.float64), self.mesh_triangles, self._incidence)

    def release(self) -> None:
        for obj in (self.vao, self.plain_vao, self.browless_vao, self.interior_vao, self.vbo, self.tint,
                    self.ibo, self.program, self.plain, self.browless, self.interior):
            obj.release()
