"""Eyelashes: a fringe of hair standing out from each lid margin, drawn after the eyeballs.

A lash line painted on the skin (head/regions.py lash_tint) reads at a distance, but at 800x800
a real lid shows its lashes standing off it, curving up from the upper lid and down from the
lower one, longest at the outer third (issue 19). Each lid's lashes are a ribbon: per margin
vertex a root on the margin, a middle and a tip, set each frame from the solved mesh (the
margin vertex, its normal and the direction from the margin into the lid skin), so the lashes
follow the lids when they blink, widen or squeeze, and turn with the head. lash.frag draws the
ribbon as separate tapering strands (a stripe field along the margin with a hash per strand
for its length and thickness) with alpha, blended over the face and the eyes, without writing
depth.

The margins are the eye openings' boundary loops (``openings.boundary_loops``) near the eye
landmarks; a mesh without eye landmarks has no lashes.
"""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np
import scipy.sparse as sp

from puppeteer.face.geometry import boundary_edges, normalise, vertex_normals
from puppeteer.face.mesh import FaceMesh
from puppeteer.render.camera import Camera, gl
from puppeteer.render.lights import Studio, srgb_to_linear
from puppeteer.render.openings import boundary_loops
from puppeteer.render.programs import load_program, set_uniforms

LASH = (0.10, 0.075, 0.06)      # sRGB: darker than the brows


@dataclass(frozen=True)
class LashShape:
    """One lid's lashes.

    Attributes:
        length: cm, at the longest.
        peak: where along the margin they are longest (0 the inner canthus, 1 the outer).
        lean: how far a lash leans from the skin's normal into the lid (up from the upper lid,
            down from the lower) at its root and at its tip: the curl.
        density: strands per cm along the margin.
    """

    length: float
    peak: float
    lean: tuple[float, float]
    density: float


UPPER = LashShape(length=0.7, peak=0.7, lean=(0.2, 0.9), density=16.0)
LOWER = LashShape(length=0.3, peak=0.75, lean=(0.6, 1.2), density=7.0)
ROWS = (0.0, 0.5, 1.0)          # root, middle, tip along a lash
BARE = 0.12                     # the inner part of each margin without lashes


def _margins(mesh: FaceMesh) -> list[tuple[np.ndarray, bool, float]]:
    """(margin vertices from the inner canthus to the outer, upper?, side) for each lid."""
    n = mesh.n_vertices
    out: list[tuple[np.ndarray, bool, float]] = []
    if not all(f"eye_{side}_center" in mesh.landmarks for side in ("right", "left")):
        return out
    edges = boundary_edges(mesh.triangles)
    every = boundary_loops(mesh.triangles, n)
    for side_name, sign in (("right", -1.0), ("left", 1.0)):
        centre = np.asarray(mesh.landmarks[f"eye_{side_name}_center"])
        loops = [loop for loop in every if np.linalg.norm(mesh.vertices[loop, :2].mean(axis=0) - centre[:2]) < 1.0]
        if not loops:
            return []
        loop = _ordered(max(loops, key=len), edges)
        xy = mesh.vertices[loop, :2]
        lateral = (xy[:, 0] - centre[0]) * sign              # increases towards the outer canthus
        inner, outer = int(np.argmin(lateral)), int(np.argmax(lateral))
        k = len(loop)
        first = loop[(inner + np.arange((outer - inner) % k + 1)) % k]
        second = loop[(inner - np.arange((inner - outer) % k + 1)) % k]
        upper_first = mesh.vertices[first, 1].mean() > mesh.vertices[second, 1].mean()
        out.append((first, bool(upper_first), sign))
        out.append((second, not upper_first, sign))
    return out


def _ordered(loop: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """The vertices of one boundary loop in their order round it (``edges``: the mesh's
    boundary edges, geometry.boundary_edges)."""
    members = set(loop.tolist())
    boundary = [e for e in edges.tolist() if e[0] in members]
    nxt: dict[int, list[int]] = {}
    for a, b in boundary:
        nxt.setdefault(a, []).append(b)
        nxt.setdefault(b, []).append(a)
    order = [int(loop[0])]
    prev = -1
    while True:
        here = order[-1]
        step = next(v for v in nxt[here] if v != prev)
        if step == order[0]:
            return np.array(order)
        prev = here
        order.append(step)


def _into_lid(mesh: FaceMesh, margin: np.ndarray) -> sp.csr_matrix:
    """(K, N) averaging matrix: row k is the mean of margin vertex k's neighbours off the margin."""
    tris = np.asarray(mesh.triangles, dtype=np.int64)
    on = np.zeros(mesh.n_vertices, bool)
    on[margin] = True
    rows, cols = [], []
    for k, v in enumerate(margin):
        around = np.unique(tris[(tris == v).any(axis=1)].ravel())
        around = around[~on[around]]
        rows += [k] * len(around)
        cols += around.tolist()
    m = sp.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(margin), mesh.n_vertices))
    return sp.diags(1.0 / np.maximum(np.asarray(m.sum(axis=1)).ravel(), 1)) @ m


class Lid:
    """One lid's lash ribbon: the margin, the lash shape along it and the ribbon's static data."""

    def __init__(self, mesh: FaceMesh, margin: np.ndarray, upper: bool) -> None:
        self.margin = margin
        self.upper = upper
        p = UPPER if upper else LOWER
        self.into = _into_lid(mesh, margin)
        rest = mesh.vertices[margin]
        arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(rest, axis=0), axis=1))]
        t = arc / max(arc[-1], 1e-9)
        # longest at ``peak``, short at both canthi, none over the inner ``BARE`` of the margin
        # (a lid has no lashes over its tear duct; the pink caruncle shows there)
        t = np.clip((t - BARE) / (1.0 - BARE), 0.0, 1.0)
        shape = np.where(t < p.peak, np.sin(0.5 * np.pi * t / p.peak) ** 1.6,
                         np.cos(0.5 * np.pi * (t - p.peak) / (1.0 - p.peak) * 0.8))
        self.length = p.length * np.clip(shape, 0.0, 1.0) ** 0.7
        self.lean = p.lean
        self.along = (arc * p.density).astype(np.float32)   # strand coordinate along the margin

    def points(self, vertices: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """(len(ROWS), K, 3) root, middle and tip of the lash over each margin vertex."""
        root = vertices[self.margin]
        lid = normalise(self.into @ vertices - root)           # from the margin into the lid
        n = normals[self.margin]
        lid = normalise(lid - np.einsum("ij,ij->i", lid, n)[:, None] * n)
        base = normalise(n + self.lean[0] * lid)
        tip = normalise(n + self.lean[1] * lid)
        half = 0.5 * self.length[:, None]
        middle = root + half * base
        return np.stack([root, middle, middle + half * tip])


class LashRenderer:
    """The four lash ribbons of a face with eyes, posed from the solved mesh every frame."""

    def __init__(self, ctx: moderngl.Context, mesh: FaceMesh, studio: Studio | None = None) -> None:
        self.ctx = ctx
        self.studio = studio or Studio()
        self.lids = [Lid(mesh, margin, upper) for margin, upper, _ in _margins(mesh)]
        self.program = load_program(ctx, "lash.vert", "lash.frag")
        set_uniforms(self.program, u_lash=srgb_to_linear(LASH))
        quads, static, first = [], [], 0
        rows = len(ROWS)
        for lid in self.lids:
            k = len(lid.margin)
            idx = first + np.arange(rows * k).reshape(rows, k)
            a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]
            quads.append(np.stack([a, b, c, a, c, d], axis=-1).reshape(-1, 3))
            v = np.repeat(np.asarray(ROWS, np.float32), k)
            presence = np.clip(lid.length / (0.3 * max(lid.length.max(), 1e-9)), 0.0, 1.0)
            static.append(np.c_[np.tile(lid.along, rows), v, np.tile(presence, rows)])
            first += rows * k
        self.n_points = first
        self._dynamic = np.zeros((max(first, 1), 3), dtype=np.float32)
        self.vbo = ctx.buffer(reserve=self._dynamic.nbytes, dynamic=True)
        attributes = np.vstack(static).astype(np.float32) if static else np.zeros((1, 3), np.float32)
        self.static = ctx.buffer(np.ascontiguousarray(attributes).tobytes())
        triangles = np.vstack(quads).astype(np.int32) if quads else np.zeros((1, 3), np.int32)
        self.ibo = ctx.buffer(np.ascontiguousarray(triangles).tobytes())
        self.vao = ctx.vertex_array(self.program, [(self.vbo, "3f", "in_position"),
                                                   (self.static, "3f", "in_lash")],
                                    index_buffer=self.ibo, index_element_size=4)
        self.update(mesh.vertices, vertex_normals(np.asarray(mesh.vertices, np.float64), mesh.triangles))

    def update(self, vertices: np.ndarray, normals: np.ndarray) -> None:
        """Set the lashes on this frame's solved (N, 3) vertices and unit normals."""
        if not self.lids:
            return
        parts = [lid.points(vertices, normals).reshape(-1, 3) for lid in self.lids]
        self._dynamic[:] = np.vstack(parts)
        self.vbo.write(self._dynamic)

    def draw(self, camera: Camera, fbo: moderngl.Framebuffer) -> None:
        """Blend the lashes into ``fbo`` (depth tested against the face and eyes, not written)."""
        if not self.lids:
            return
        fbo.use()
        set_uniforms(self.program, u_view_proj=gl(camera.view_projection()), **self.studio.uniforms(camera))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.BLEND)
        self.ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA,  # type: ignore[assignment]  # moderngl-stubs: blend_func also takes four factors
                               moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)
        fbo.depth_mask = False
        try:
            self.vao.render(moderngl.TRIANGLES)
        finally:
            fbo.depth_mask = True
            self.ctx.disable(moderngl.BLEND)
            self.ctx.blend_func = moderngl.DEFAULT_BLENDING  # type: ignore[assignment]  # moderngl-stubs: DEFAULT_BLENDING is typed as an int

    def release(self) -> None:
        for obj in (self.vao, self.vbo, self.static, self.ibo, self.program):
            obj.release()
