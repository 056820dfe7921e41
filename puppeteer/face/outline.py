"""A smooth outline for drawing: the mesh's long edges split on curves through their ends.

Why: the head is solved at the paper's density, and away from the face that is coarse (the
cranium's samples 1.25 cm apart, the sides 1.7, the neck 2.4: configs/face/head.toml
[density]). Where such a region turns away from the camera the outline is a chain of straight
edges, and at 800x800 their corners showed (issue 19): the crown, the back of the skull, the
jaw line and the neck looked polygonal. Shading normals cannot round an outline, the vertices'
positions decide it; more vertices for the solver would cost every solve (and LOD 0 may have
at most 3,200), so the drawing refines the solved mesh instead, and the solver, its vertex
count and everything that exports the mesh stay as they are.

Each edge at least ``min_length`` long is split, twice over (a 2.4 cm edge becomes four of
0.6 cm; 0.8 cm looked no smoother and drew 30% more triangles, each of which llvmpipe pays for). The new vertex lies on the line through the edge's midpoint along the mean of its
ends' normals, at a height ``h`` above the midpoint fixed on the rest mesh:

    m = (p0 + p1) / 2 + h (n0 + n1) / |n0 + n1|,    normal (n0 + n1) / |n0 + n1|,

``h`` being the height there of the edge curve of a PN triangle (Vlachos, Peters, Boyd,
Mitchell, "Curved PN triangles", I3D 2001), the cubic that leaves each end in its tangent plane
(on a circle it lies on the arc to second order). Posed, the new vertices ride on their edge's
ends and normals, so they follow the jaw and the muscles; a frame costs a few array operations
(about 0.6 ms for the default head). Casting the new rest vertices onto the head's own surface
(``HeadShape``, as the levels of detail do) was tried and looked worse: the surface has small
ridges the solved mesh does not sample (where the face's slab meets the cranium at the crown),
and the cast vertices drew them as a corner in the front view's outline.

Triangles follow their edges (red-green refinement): one, two or three split edges make two,
three or four triangles, so a split edge's new vertex is shared by both its triangles and no
crack opens. Edges on a boundary (the lid margins, the lip seam, a mask's rim) stay straight,
and so do those whose ends' normals differ by more than ``max_angle`` (a crease, such as the
ear's attachment or the neck's cut): a curve through a crease would bulge.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puppeteer.face.geometry import normalise, vertex_normals

MIN_LENGTH = 1.0    # cm: the face's own edges (0.3-0.45 cm spacing) stay as solved; see docs/expressions.md
MAX_ANGLE = 40.0    # degrees between the ends' normals beyond which an edge is a crease
LEVELS = 2


@dataclass(frozen=True)
class Split:
    """One level of refinement.

    Attributes:
        ends: (K, 2) the vertices (of the level's input) at the ends of each split edge; the
            k-th split edge's new vertex is number ``n_in + k``.
        heights: (K,) the new vertices' heights above their edge's midpoint (see the module).
    """

    ends: np.ndarray
    heights: np.ndarray


def _edges(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unique sorted edges (E, 2), each triangle's edges (M, 3) as indices into them (edge k of
    a triangle runs from corner k to corner k + 1), and how many triangles share each edge."""
    e = np.sort(np.stack([triangles, np.roll(triangles, -1, axis=1)], axis=2).reshape(-1, 2), axis=1)
    edges, inverse, count = np.unique(e, axis=0, return_inverse=True, return_counts=True)
    return edges, inverse.reshape(-1, 3), count


def midpoint_frames(vertices: np.ndarray, normals: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(K, 3) edge midpoints and (K, 3) unit mean normals of the edges ``ends`` (K, 2)."""
    a, b = ends[:, 0], ends[:, 1]
    return 0.5 * (vertices[a] + vertices[b]), normalise(normals[a] + normals[b])


def pn_heights(vertices: np.ndarray, normals: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """(K,) heights of the PN edge curves' midpoints above the edges' midpoints, along the mean
    normal: the curve's midpoint is (p0 + p1) / 2 - ((d.n0) n0 - (d.n1) n1) / 8, d = p1 - p0."""
    p0, p1 = vertices[ends[:, 0]], vertices[ends[:, 1]]
    n0, n1 = normals[ends[:, 0]], normals[ends[:, 1]]
    d = p1 - p0
    offset = -(np.einsum("ij,ij->i", d, n0)[:, None] * n0 - np.einsum("ij,ij->i", d, n1)[:, None] * n1) / 8.0
    return np.einsum("ij,ij->i", offset, normalise(n0 + n1))


def split_triangles(vertices: np.ndarray, triangles: np.ndarray, split: np.ndarray,
                    edges: np.ndarray, tri_edges: np.ndarray) -> np.ndarray:
    """The triangles after splitting the edges ``split`` (E,) bool of ``edges``; ``vertices``
    holds the rest positions of the mesh's and then of the new vertices (in edge order)."""
    n = len(vertices) - int(split.sum())
    new = np.full(len(edges), -1)
    new[split] = n + np.arange(int(split.sum()))
    out = [triangles[~split[tri_edges].any(axis=1)]]
    for shift in range(3):          # turn each triangle so that its pattern has a canonical form
        tri = np.roll(triangles, -shift, axis=1)
        m = new[np.roll(tri_edges, -shift, axis=1)]          # m[:, k]: new vertex on edge k or -1
        s = m >= 0
        a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
        one = s[:, 0] & ~s[:, 1] & ~s[:, 2]                  # only edge a-b
        out += [np.c_[a, m[:, 0], c][one], np.c_[m[:, 0], b, c][one]]
        two = s[:, 0] & s[:, 1] & ~s[:, 2]                   # a-b and b-c, not c-a
        a2, b2, c2, ab, bc = a[two], b[two], c[two], m[two, 0], m[two, 1]
        # the quad a, ab, bc, c: cut along its shorter diagonal
        short = (np.linalg.norm(vertices[a2] - vertices[bc], axis=1)
                 <= np.linalg.norm(vertices[ab] - vertices[c2], axis=1))[:, None]
        out += [np.c_[ab, b2, bc], np.where(short, np.c_[a2, ab, bc], np.c_[a2, ab, c2]),
                np.where(short, np.c_[a2, bc, c2], np.c_[ab, bc, c2])]
    full = new[tri_edges].min(axis=1) >= 0
    a, b, c = triangles[full].T
    ab, bc, ca = new[tri_edges[full]].T
    out += [np.c_[a, ab, ca], np.c_[ab, b, bc], np.c_[ca, bc, c], np.c_[ab, bc, ca]]
    return np.vstack(out).astype(np.int32)


class OutlineRefinement:
    """How one mesh is drawn refined: the splits and the triangles after them.

    The first ``n_in`` vertices of a refined frame are the mesh's own, in order, so indices into
    the mesh (boundary loops, landmarks) stay valid; the new ones follow, level by level.
    """

    def __init__(self, n_in: int, splits: tuple[Split, ...], triangles: np.ndarray) -> None:
        self.n_in = n_in
        self.splits = splits
        self.triangles = np.asarray(triangles, dtype=np.int32)
        self.n_vertices = n_in + sum(len(s.ends) for s in splits)

    @classmethod
    def plan(cls, vertices: np.ndarray, triangles: np.ndarray, levels: int = LEVELS,
             min_length: float = MIN_LENGTH, max_angle: float = MAX_ANGLE) -> OutlineRefinement:
        """The refinement of the rest mesh ``vertices`` (N, 3), ``triangles`` (M, 3)."""
        vertices = np.asarray(vertices, dtype=np.float64)
        triangles = np.asarray(triangles, dtype=np.int64)
        n_in = len(vertices)
        normals = vertex_normals(vertices, triangles)
        splits = []
        for _ in range(levels):
            edges, tri_edges, count = _edges(triangles)
            length = np.linalg.norm(vertices[edges[:, 1]] - vertices[edges[:, 0]], axis=1)
            cos = np.einsum("ij,ij->i", normals[edges[:, 0]], normals[edges[:, 1]])
            split = (length >= min_length) & (count == 2) & (cos >= np.cos(np.radians(max_angle)))
            if not split.any():
                break
            ends = edges[split]
            mid, up = midpoint_frames(vertices, normals, ends)
            h = pn_heights(vertices, normals, ends)
            splits.append(Split(ends, h))
            vertices = np.vstack([vertices, mid + h[:, None] * up])
            normals = np.vstack([normals, up])
            triangles = split_triangles(vertices, triangles, split, edges, tri_edges)
        return cls(n_in, tuple(splits), triangles)

    @classmethod
    def none(cls, n_vertices: int, triangles: np.ndarray) -> OutlineRefinement:
        """The mesh drawn as it is."""
        return cls(n_vertices, (), triangles)

    def refine(self, vertices: np.ndarray, normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(n_vertices, 3) positions and unit normals of the refined frame from the mesh's
        posed (N, 3) vertices and unit normals."""
        out_v = np.empty((self.n_vertices, 3))
        out_n = np.empty((self.n_vertices, 3))
        out_v[:self.n_in], out_n[:self.n_in] = vertices, normals
        n = self.n_in
        for split in self.splits:
            k = len(split.ends)
            mid, up = midpoint_frames(out_v, out_n, split.ends)
            out_v[n:n + k] = mid + split.heights[:, None] * up
            out_n[n:n + k] = up
            n += k
        return out_v, out_n

    def interpolate(self, values: np.ndarray) -> np.ndarray:
        """Per-vertex ``values`` (N, ...) carried to the refined vertices: a new vertex takes
        the mean of its edge's ends (what the rasteriser would have drawn at that point)."""
        values = np.asarray(values)
        out = np.empty((self.n_vertices, *values.shape[1:]), dtype=values.dtype)
        out[:self.n_in] = values
        n = self.n_in
        for split in self.splits:
            k = len(split.ends)
            out[n:n + k] = 0.5 * (out[split.ends[:, 0]] + out[split.ends[:, 1]])
            n += k
        return out

    def arrays(self) -> dict[str, np.ndarray]:
        """The plan as named arrays (``FaceMesh.outline``, the head's cache file)."""
        out = {"triangles": self.triangles}
        for k, split in enumerate(self.splits):
            out[f"ends{k}"] = np.asarray(split.ends, dtype=np.int32)
            out[f"heights{k}"] = np.asarray(split.heights, dtype=np.float64)
        return out

    @classmethod
    def from_arrays(cls, n_in: int, arrays: dict[str, np.ndarray]) -> OutlineRefinement:
        """The plan ``arrays`` wrote for a mesh of ``n_in`` vertices."""
        levels = sum(1 for k in arrays if k.startswith("ends"))
        splits = tuple(Split(np.asarray(arrays[f"ends{k}"], dtype=np.intp), np.asarray(arrays[f"heights{k}"]))
                       for k in range(levels))
        return cls(n_in, splits, arrays["triangles"])

    @classmethod
    def of_mesh(cls, mesh) -> OutlineRefinement:
        """How ``mesh`` (a FaceMesh) is drawn: its own plan, or as it is when it has none."""
        if not mesh.outline:
            return cls.none(mesh.n_vertices, mesh.triangles)
        return cls.from_arrays(mesh.n_vertices, mesh.outline)
