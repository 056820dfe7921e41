"""The lips as a uniform cubic B-spline surface fitted to the mesh (paper 2.2).

Parameterisation (``LipCoordinates``): the surface is a ring round the mouth. u runs once round
it, periodic: 0 at the subject's right corner, along the upper lip to the left corner at 1/2,
back along the lower lip; v runs across, from the seam (v = 0, the surface's inner edge) out
through the red of the lip into the skin (v = 1, its outer edge). So the upper lip is the half
u in (0, 1/2) of every row and the lower lip the other half; the corners are ordinary points in
the middle of the surface (no seam between upper and lower lip but the mouth opening itself).
u and v come from elliptic coordinates about the seam (``mouth_frame``):

    u = (nu - d sin(2 nu) / 2) / 2 pi     (d: columns a little closer in the lips' middle)
    v = (mu / (reach mu_lip(nu))) ^ gamma (mu_lip: the lips' extent, fitted to the sub-regions)

The grid is 24 x 6 (the paper's): 24 control columns round the mouth (12 per lip) and 6 rows
across, of which the outer ones lie in the skin. Every mesh vertex with v <= 1 keeps its (u, v)
and is carried by the surface. The lips proper (v <= blend_from, holding both lip sub-regions)
are evaluated from it exactly; from there (v = reach ^ -gamma) to v = 1 a vertex mixes the surface's displacement
with its own (weight W falling smoothly from 1 to 0), so the surface hands over to the skin
without a seam. Evaluating all of them is one product with the fixed (L, 144) basis matrix.

Fitting: weighted least squares of the basis matrix against the rest vertices, the seam weighted
up (it must keep the lips apart), plus a small penalty on the control grid's second differences
(controls with little data stay in line), then made exactly mirror-symmetric. The fit error is
kept (``fit_error``); it is largest where the authored lips have features narrower than a span
(the crease of the vermilion border), a fraction of a millimetre.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

from puppeteer.face import bspline
from puppeteer.face.geometry import boundary_vertices
from puppeteer.face.mesh import FaceMesh
from puppeteer.face.mouth_config import LipParams
from puppeteer.face.mouth_frame import TAU, MouthFrame

MIRROR = np.array([-1.0, 1.0, 1.0])
#: column r of the flags of a mirrored control is column MIRROR_REGION[r] of the original
#: (regions 1-5 are the right side, 6-10 the left, 11 the rest)
MIRROR_REGION = np.r_[np.arange(5, 10), np.arange(0, 5), 10]


def smoothstep(t: np.ndarray) -> np.ndarray:
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _envelope_terms(nu: np.ndarray) -> np.ndarray:
    return np.stack([np.ones_like(nu), np.cos(2.0 * nu), np.sin(nu)], axis=-1)


@dataclass(frozen=True)
class LipCoordinates:
    """The map from a point's elliptic coordinates to the surface's (u, v), and back for u."""

    frame: MouthFrame
    envelope: np.ndarray      # (3,) coefficients of mu_lip(nu)
    reach: float
    gamma: float
    density: float

    @classmethod
    def fit(cls, frame: MouthFrame, mesh: FaceMesh, params: LipParams) -> "LipCoordinates":
        """mu_lip: the smallest envelope of its family (least mean) holding every lip vertex.

        A linear programme in the three coefficients: minimise the mean of mu_lip round the
        mouth (the constant term) subject to mu_lip(nu) >= mu at every lip sub-region vertex.
        """
        lip = mesh.subregions["upper_lip"] | mesh.subregions["lower_lip"]
        if not lip.any():
            raise ValueError("the mesh has no lip sub-regions to fit the lip surface to")
        mu, nu = frame.elliptic(mesh.vertices[lip])
        result = linprog(c=[1.0, 0.0, 0.0], A_ub=-_envelope_terms(nu), b_ub=-mu * (1.0 + 1e-9),
                         bounds=[(0.0, None), (None, None), (None, None)], method="highs")
        if not result.success:
            raise ValueError(f"cannot fit the lips' extent: {result.message}")
        return cls(frame, np.asarray(result.x), params.reach, params.gamma, params.middle_density)

    def lip_extent(self, nu: np.ndarray) -> np.ndarray:
        return _envelope_terms(np.asarray(nu, dtype=np.float64)) @ self.envelope

    def u_of_nu(self, nu: np.ndarray) -> np.ndarray:
        nu = np.asarray(nu, dtype=np.float64)
        return ((nu - 0.5 * self.density * np.sin(2.0 * nu)) / TAU) % 1.0

    def nu_of_u(self, u: np.ndarray) -> np.ndarray:
        """Inverse of ``u_of_nu`` (Newton's method; the map is monotone for density < 1)."""
        target = np.asarray(u, dtype=np.float64) * TAU
        nu = target.copy()
        for _ in range(30):
            f = nu - 0.5 * self.density * np.sin(2.0 * nu) - target
            nu -= f / (1.0 - self.density * np.cos(2.0 * nu))
        return nu

    def uv(self, points: np.ndarray) -> np.ndarray:
        """(L, 2) surface parameters of (L, 3) points (v > 1 outside the surface)."""
        mu, nu = self.frame.elliptic(points)
        v = (mu / (self.reach * self.lip_extent(nu))) ** self.gamma
        return np.stack([self.u_of_nu(nu), v], axis=-1)

    @property
    def lip_v(self) -> float:
        """v of the lips' own extent (every lip sub-region vertex lies at or inside it)."""
        return (1.0 / self.reach) ** self.gamma


def _second_differences(nu: int, nv: int) -> np.ndarray:
    """(R, nu * nv) second differences of the control grid, round u and across v."""
    index = np.arange(nu * nv).reshape(nu, nv)
    rows = []
    for j in range(nu):
        for i in range(nv):
            r = np.zeros(nu * nv)
            r[[index[(j - 1) % nu, i], index[(j + 1) % nu, i]]] = 1.0
            r[index[j, i]] = -2.0
            rows.append(r)
            if 1 <= i <= nv - 2:
                r = np.zeros(nu * nv)
                r[[index[j, i - 1], index[j, i + 1]]] = 1.0
                r[index[j, i]] = -2.0
                rows.append(r)
    return np.array(rows)


class LipSurface:
    """The fitted lip surface of a mesh and the vertices it carries.

    Attributes:
        coords: the (u, v) map. nu, nv: the grid size.
        vertices: (L,) indices of the carried vertices; ``uv`` (L, 2) their fixed parameters;
            ``weight`` (L,) W, 1 on the lips proper, falling to 0 towards v = 1.
        basis: (L, nu * nv) the surface's basis at their (u, v).
        rest_controls: (nu * nv, 3) the fitted control points; ``control_uv`` their (u, v).
        fit_error: (L,) distance (cm) of each carried vertex from the fitted rest surface.
        seam: (L,) bool, the carried vertices on the lip seam (the mouth opening's rim).
    """

    def __init__(self, mesh: FaceMesh, frame: MouthFrame, params: LipParams) -> None:
        self.params = params
        self.nu, self.nv = params.grid
        self.coords = LipCoordinates.fit(frame, mesh, params)
        uv_all = self.coords.uv(mesh.vertices)
        inside = (mesh.region != 11) & (uv_all[:, 1] <= 1.0)
        self.vertices = np.flatnonzero(inside)
        self.uv = uv_all[self.vertices]
        v = self.uv[:, 1]
        lip_v = self.coords.lip_v
        self.weight = 1.0 - smoothstep((v - lip_v) / (1.0 - lip_v))
        self.basis = bspline.surface(self.uv[:, 0], v, self.nu, self.nv)
        self.seam = boundary_vertices(mesh.triangles, mesh.n_vertices)[self.vertices]
        self.rest_controls = self.fit(mesh.vertices[self.vertices])
        self.fit_error = np.linalg.norm(self.basis @ self.rest_controls - mesh.vertices[self.vertices], axis=1)
        self.control_uv = np.stack(np.meshgrid(bspline.periodic_centres(self.nu),
                                               bspline.open_centres(self.nv), indexing="ij"), -1).reshape(-1, 2)

    def fit(self, target: np.ndarray) -> np.ndarray:
        """(nu * nv, 3) mirror-symmetric controls whose surface best meets (L, 3) ``target`` at
        the carried vertices (positions, or a displacement field: the fit is linear)."""
        w = np.where(self.seam, self.params.seam_weight, 1.0)[:, None]
        penalty = np.sqrt(self.params.smoothing) * _second_differences(self.nu, self.nv)
        a = np.vstack([self.basis * w, penalty])
        b = np.vstack([target * w, np.zeros((len(penalty), 3))])
        return self.symmetric(np.linalg.lstsq(a, b, rcond=None)[0])

    def mirror_index(self) -> np.ndarray:
        """(nu * nv,) the control each control mirrors onto (u -> 1/2 - u)."""
        j, i = np.divmod(np.arange(self.nu * self.nv), self.nv)
        return ((self.nu // 2 - j) % self.nu) * self.nv + i

    def symmetric(self, controls: np.ndarray) -> np.ndarray:
        """Controls averaged with their mirror images: an exactly left-right symmetric surface."""
        return 0.5 * (controls + controls[self.mirror_index()] * MIRROR)

    @property
    def lips(self) -> np.ndarray:
        """(L,) bool: carried vertices evaluated from the surface alone (W = 1): the lips proper."""
        return self.weight >= 1.0

    def evaluate(self, controls: np.ndarray) -> np.ndarray:
        """(L, 3) surface points at the carried vertices' (u, v) for (nu * nv, 3) controls."""
        return self.basis @ controls

    def control_regions(self, region: np.ndarray) -> np.ndarray:
        """(nu * nv, 11) bool: each control takes the region of the vertex it weighs most.

        That vertex's muscles are the ones the control would have carried in the mesh (the
        cut-off of paper 5, for points that are not vertices). Flags are made mirror-symmetric
        (a control on the midline takes both sides' region), so that a muscle and its mirror
        image move mirrored lips.
        """
        strongest = self.vertices[np.argmax(self.basis, axis=0)]
        flags = np.zeros((self.nu * self.nv, 11), dtype=bool)
        flags[np.arange(len(strongest)), region[strongest] - 1] = True
        return flags | flags[self.mirror_index()][:, MIRROR_REGION]
