"""Per-eye lid data computed once from the mesh: margins, hinge coordinates, fall-off weights.

The lids turn about a *hinge*: the line through the eyeball centre parallel to x. A point p has
hinge coordinates (s, rho, phi): s the lateral offset from the centre (positive towards the
temple on both sides, so that the two eyes mirror), rho the distance from the hinge and phi the
elevation about it (atan2(dy, dz), 0 straight ahead, positive up). Turning about the hinge keeps
s and rho and so the distance from the eyeball centre: this is Parke's spherical mapping, and
the reason a lid that starts outside the eyeball stays outside.

Everything here is found from the mesh rather than from the procedural head's parameters, so an
imported mesh with the same regions and eye-centre landmarks gets lids too:
- the lid margins are the mesh's boundary vertices (edges of a single triangle) in the eye's
  upper and lower eyelid regions; the canthi are the margin's extreme vertices in s, shared by
  both margins;
- the margins as functions of s (phi and rho interpolated along each margin), the rest opening
  g(s) = phi_upper(s) - phi_lower(s) and its ``shape`` g / max g, which is 1 at the widest part
  of the opening and 0 at the canthi, where the lids are attached;
- the fall-off weight of the lid skin: the harmonic function on the lid region's vertices that
  is 1 on the margin and 0 on the neighbouring vertices outside the region (the discrete
  Laplace equation with uniform weights), then raised to ``falloff_power`` and smoothstepped.
  Harmonic because it falls off smoothly and monotonically from the margin to the region's edge
  whatever shape the region has, and reaches zero exactly where the still skin begins.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.spatial import cKDTree

from puppeteer.errors import UserError
from puppeteer.face.geometry import boundary_vertices
from puppeteer.face.mesh import REGION_NUMBER, FaceMesh

SIDE_SIGN = {"right": -1.0, "left": 1.0}   # x of the temple side of each eye, relative to its centre


def adjacency(triangles: np.ndarray, n_vertices: int) -> sp.csr_matrix:
    """(N, N) symmetric 0/1 matrix of the mesh's edges."""
    tris = np.asarray(triangles, dtype=np.int64)
    a, b = tris[:, [0, 1, 2]].reshape(-1), tris[:, [1, 2, 0]].reshape(-1)
    m = sp.coo_matrix((np.ones(len(a)), (a, b)), shape=(n_vertices, n_vertices)).tocsr()
    m = ((m + m.T) > 0).astype(np.float64)
    return m.tocsr()


def harmonic(adj: sp.csr_matrix, region: np.ndarray, ones: np.ndarray) -> np.ndarray:
    """(N,) the discrete harmonic function on ``region`` that is 1 on ``ones``, 0 off the region.

    Unknowns are the region's vertices not in ``ones``; each equals the mean of its neighbours.
    A vertex with no path to the outside takes 1 (it is then part of the margin's block).
    """
    value = ones.astype(np.float64)
    free = region & ~ones
    idx = np.flatnonzero(free)
    if not len(idx):
        return value
    sub = adj[idx][:, idx]
    degree = np.asarray(adj[idx].sum(axis=1)).ravel()
    rhs = np.asarray(adj[idx][:, np.flatnonzero(ones)].sum(axis=1)).ravel()
    system = sp.diags(degree) - sub
    value[idx] = spla.spsolve(system.tocsc(), rhs)
    return np.clip(value, 0.0, 1.0)


def smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def hinge_coordinates(points: np.ndarray, centre: np.ndarray, side: str) -> tuple[np.ndarray, ...]:
    """(s, rho, phi) of (n, 3) points about the hinge of the eye at ``centre`` (see module doc)."""
    rel = np.asarray(points, dtype=np.float64) - centre
    s = SIDE_SIGN[side] * rel[:, 0]
    return s, np.hypot(rel[:, 1], rel[:, 2]), np.arctan2(rel[:, 1], rel[:, 2])


@dataclass(frozen=True)
class Margin:
    """One lid margin as a function of s: sorted s with phi and rho there (canthi included)."""

    s: np.ndarray
    phi: np.ndarray
    rho: np.ndarray

    def at(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(phi, rho) of the margin at ``s``; held at the canthi's values beyond them."""
        return np.interp(s, self.s, self.phi), np.interp(s, self.s, self.rho)


@dataclass(frozen=True)
class Lid:
    """One lid (upper or lower) of one eye: its vertices and their per-vertex constants.

    Attributes:
        vertices: (n,) indices into the mesh.
        margin: (n,) bool, the vertex is on the lid margin.
        s, rho, phi: (n,) rest hinge coordinates.
        weight: (n,) fall-off, 1 on the margin, 0 at the edge of the lid region.
        shape: (n,) rest opening at the vertex's s over the widest opening (0 at the canthi).
        rho_gap: (n,) the other margin's rho minus this margin's, at the vertex's s.
    """

    vertices: np.ndarray
    margin: np.ndarray
    s: np.ndarray
    rho: np.ndarray
    phi: np.ndarray
    weight: np.ndarray
    shape: np.ndarray
    rho_gap: np.ndarray


@dataclass(frozen=True)
class EyeLids:
    """Both lids of one eye, the margins and the widest rest opening (radians)."""

    side: str
    centre: np.ndarray
    upper: Lid
    lower: Lid
    upper_margin: Margin
    lower_margin: Margin
    widest: float


def _margin(s: np.ndarray, phi: np.ndarray, rho: np.ndarray, ends: np.ndarray) -> Margin:
    s_all, phi_all, rho_all = (np.concatenate([a, e]) for a, e in zip((s, phi, rho), ends))
    order = np.argsort(s_all, kind="stable")
    s_sorted, keep = np.unique(s_all[order], return_index=True)
    return Margin(s_sorted, phi_all[order][keep], rho_all[order][keep])


def eye_lids(mesh: FaceMesh, side: str, falloff_power: float = 1.0, adj: sp.csr_matrix | None = None,
             boundary: np.ndarray | None = None) -> EyeLids:
    """The lid data of the ``side`` ("right" or "left") eye of ``mesh``; UserError if it has no lids."""
    key = f"eye_{side}_center"
    if key not in mesh.landmarks:
        raise UserError(f"mesh has no landmark {key}; the eyelids need both eye centres")
    centre = np.asarray(mesh.landmarks[key], dtype=np.float64).reshape(3)
    n = mesh.n_vertices
    adj = adjacency(mesh.triangles, n) if adj is None else adj
    boundary = boundary_vertices(mesh.triangles, n) if boundary is None else boundary
    in_upper = mesh.region == REGION_NUMBER[f"{side}_upper_eyelid"]
    in_lower = mesh.region == REGION_NUMBER[f"{side}_lower_eyelid"]
    up_m, lo_m = boundary & in_upper, boundary & in_lower
    if up_m.sum() < 2 or lo_m.sum() < 1:
        raise UserError(f"mesh has no {side} eye opening: no boundary vertices in its eyelid regions "
                        f"({int(up_m.sum())} upper, {int(lo_m.sum())} lower)")
    margin_idx = np.flatnonzero(up_m | lo_m)
    s_m, rho_m, phi_m = hinge_coordinates(mesh.vertices[margin_idx], centre, side)
    canthi = [int(np.argmin(s_m)), int(np.argmax(s_m))]
    ends = np.stack([a[canthi] for a in (s_m, phi_m, rho_m)])
    margins = {}
    for name, mask in (("upper", up_m), ("lower", lo_m)):
        s, rho, phi = hinge_coordinates(mesh.vertices[mask], centre, side)
        margins[name] = _margin(s, phi, rho, ends)
    grid_s = np.union1d(margins["upper"].s, margins["lower"].s)
    opening = margins["upper"].at(grid_s)[0] - margins["lower"].at(grid_s)[0]
    widest = float(opening.max())
    if not widest > 0.0:
        raise UserError(f"the {side} eye opening has no height (upper margin not above the lower)")
    lids = {}
    for name, region, ones in (("upper", in_upper, up_m), ("lower", in_lower, lo_m)):
        weight = harmonic(adj, region, ones)
        idx = np.flatnonzero(region)
        s, rho, phi = hinge_coordinates(mesh.vertices[idx], centre, side)
        up_phi, up_rho = margins["upper"].at(s)
        lo_phi, lo_rho = margins["lower"].at(s)
        shape = np.clip((up_phi - lo_phi) / widest, 0.0, 1.0)
        rho_gap = (lo_rho - up_rho) if name == "upper" else (up_rho - lo_rho)
        lids[name] = Lid(vertices=idx, margin=ones[idx], s=s, rho=rho, phi=phi,
                         weight=smoothstep(weight[idx] ** falloff_power), shape=shape, rho_gap=rho_gap)
    return EyeLids(side, centre, lids["upper"], lids["lower"], margins["upper"], margins["lower"], widest)


def symmetrised(right: EyeLids, left: EyeLids, vertices: np.ndarray) -> tuple[EyeLids, EyeLids]:
    """Both eyes with the mean of their fall-off weights, if each lid is the other's mirror image.

    The default head is built mirror-symmetric, but its triangulation (a convex hull) may split
    a symmetric quad along different diagonals on the two sides, and the harmonic weights then
    differ by about 1e-7 between the eyes. When every lid vertex has an exact mirror vertex in
    the other eye's lid, the weights are averaged so the two eyes mirror exactly; otherwise (an
    asymmetric imported face) each eye keeps its own.
    """
    out_r, out_l = {}, {}
    for name in ("upper", "lower"):
        a, b = getattr(right, name), getattr(left, name)
        if len(a.vertices) != len(b.vertices):
            return right, left
        dist, j = cKDTree(vertices[b.vertices]).query(vertices[a.vertices] * [-1.0, 1.0, 1.0])
        if not len(dist) or dist.max() > 1e-9 or len(np.unique(j)) != len(j):
            return right, left
        mean = 0.5 * (a.weight + b.weight[j])
        weight_b = np.empty_like(mean)
        weight_b[j] = mean
        out_r[name], out_l[name] = replace(a, weight=mean), replace(b, weight=weight_b)
    return replace(right, **out_r), replace(left, **out_l)
