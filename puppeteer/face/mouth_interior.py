"""What the open mouth shows: a cavity closed behind the lip seam, teeth, gums and a tongue.

The cavity is a bag whose rim *is* the lip seam: its first ring of vertices is the mesh's seam
loop at its posed positions, and its other rings are laid out from the rim inwards and closed by
a pole at the back. So a ray through the opening, whatever the lips do, meets the bag (or what
is inside it) before anything else: no background and no hole through the head can show. The
bag is one ring per seam vertex round (u) and a few rings deep; its walls hug the inside of the
lips in front (a parabolic arch like the lips'), widen behind the teeth into cheeks, palate and
floor, and close in the throat. Each inner ring turns with the jaw by a share that starts at the
lips' own (the one-third rule at the rim) and goes, deeper in, to the jaw's full angle on the
floor and none on the palate, so the bag stretches the way a mouth does.

Upper teeth and gums are fixed to the skull; lower teeth, lower gums and the tongue follow the
jaw as one rigid body (``rigid["jaw"]``). Sizes are an adult's, scaled with the mouth's width;
positions come from the mouth frame (seam, corners, dental arch) and the jaw pivot landmarks.
"""

from __future__ import annotations

import numpy as np

from puppeteer.face import teeth
from puppeteer.face.jaw import lip_share
from puppeteer.face.mesh import FaceMesh
from puppeteer.face.mouth_config import MouthConfig, default_config
from puppeteer.face.mouth_frame import MouthFrame
from puppeteer.face.geometry import boundary_vertices

# The bag's inner rings: (half-width X, height above Y_up and below Y_down the seam, depth of
# the ring's middle below the seam's z, how far it recedes at its sides: z = z0 - K x^2, and
# how much deeper its lower half lies: the skin below the lower lip recedes), cm on a 2.45 cm
# half-mouth; then the pole behind them.
RINGS = ((2.15, 0.55, 0.62, 0.42, 0.36, 0.0),
         (2.55, 1.30, 1.45, 0.52, 0.40, 0.45),
         (2.85, 1.80, 2.15, 2.2, 0.22, 0.3),
         (2.70, 1.65, 2.05, 4.6, 0.10, 0.0),
         (1.70, 1.05, 1.25, 6.5, 0.05, 0.0))
POLE = (0.0, -0.25, 7.3)         # x, y from the seam's middle, depth behind it
LIP_TO_TEETH = 0.62              # the upper incisors' labial face behind the seam's middle
INCISAL_DROP = 0.30              # the upper incisors' edges below the seam
OVERJET, OVERBITE = 0.22, 0.25   # the lower incisors behind and above the upper ones' edges
GUM_DEPTH = 0.45
TONGUE = ((0.0, -0.62, -3.1), (1.8, 0.6, 2.4))   # centre (from the lower incisors' edge), radii


def seam_loop(mesh: FaceMesh, frame: MouthFrame) -> tuple[np.ndarray, np.ndarray]:
    """(K,) the seam's vertex indices in order round the mouth, and (K,) their rest nu.

    The seam is the rim of the mouth opening: the boundary vertices of the lip sub-regions.
    """
    lips = mesh.subregions["upper_lip"] | mesh.subregions["lower_lip"]
    rim = np.flatnonzero(boundary_vertices(mesh.triangles, mesh.n_vertices) & lips)
    if len(rim) < 4:
        raise ValueError("the mesh has no mouth opening in its lip sub-regions")
    _, nu = frame.elliptic(mesh.vertices[rim])
    order = np.argsort(nu, kind="stable")
    return rim[order], nu[order]


def _ring_shares(nu: np.ndarray, corner: float) -> np.ndarray:
    """(len(RINGS) + 1, K) jaw shares of the rings (the rim's own first), then the pole's."""
    rim = lip_share(nu, corner)
    deep = 0.5 - 0.5 * np.sin(nu)
    mix = np.linspace(0.0, 1.0, len(RINGS) + 1)[1:] ** 0.7
    return np.vstack([rim, *[(1 - m) * rim + m * deep for m in mix]])


class MouthInterior:
    """The mouth's inside for one mesh (see the module); built once, posed per frame."""

    def __init__(self, mesh: FaceMesh, config: MouthConfig | None = None) -> None:
        config = config or default_config()
        self.frame = frame = MouthFrame.from_landmarks(mesh.landmarks)
        s = self.scale = frame.half_width / 2.45
        self.pivot = 0.5 * (np.asarray(mesh.landmarks["jaw_pivot_right"], dtype=np.float64)
                            + np.asarray(mesh.landmarks["jaw_pivot_left"], dtype=np.float64))
        self.rim, self.rim_nu = seam_loop(mesh, frame)
        k = len(self.rim)
        nu = self.rim_nu
        cx, ys, zs = frame.centre[0], frame.seam_mid_y, frame.middle_z
        rings = []
        for (x, up, down, depth, recede, lower) in RINGS:
            px = cx - x * s * np.cos(nu)
            py = ys + np.where(np.sin(nu) >= 0, up, down) * s * np.sin(nu)
            pz = zs - depth * s - recede / s * (px - cx) ** 2 - lower * s * np.clip(-np.sin(nu), 0.0, 1.0)
            rings.append(np.stack([px, py, pz], -1))
        self.rings = np.array(rings)                                     # (R, K, 3) at rest
        self.pole = np.array([cx + POLE[0] * s, ys + POLE[1] * s, zs - POLE[2] * s])
        self.shares = _ring_shares(nu, config.jaw.corner_share)[1:]       # (R, K)
        self.triangles = self._bag_triangles(k, len(RINGS))
        self.depth = np.concatenate([np.zeros(k), *[np.full(k, (i + 1) / (len(RINGS) + 1)) for i in range(len(RINGS))],
                                     [1.0]])
        upper = teeth.ArchPlacement(ys - INCISAL_DROP * s, zs - LIP_TO_TEETH * s, False, s)
        jaw_arch = teeth.ArchPlacement(upper.occlusal_y + OVERBITE * s, upper.front_z - OVERJET * s, True, s)
        self.upper_teeth = teeth.arch_teeth(teeth.UPPER, upper)
        self.lower_teeth = teeth.arch_teeth(teeth.LOWER, jaw_arch)
        self.upper_gums = teeth.gum_band(teeth.UPPER, upper, GUM_DEPTH * s)
        self.lower_gums = teeth.gum_band(teeth.LOWER, jaw_arch, GUM_DEPTH * s)
        (tx, ty, tz), radii = TONGUE
        self.tongue = _tongue(np.array([cx + tx * s, jaw_arch.occlusal_y + ty * s, jaw_arch.front_z + tz * s]),
                              np.array(radii) * s)

    @staticmethod
    def _bag_triangles(k: int, rings: int) -> np.ndarray:
        """Quads between consecutive rings (the rim is ring 0), then a fan to the pole."""
        idx = np.arange(k * (rings + 1)).reshape(rings + 1, k)
        a, b = idx[:-1], np.roll(idx[:-1], -1, axis=1)
        c, d = idx[1:], np.roll(idx[1:], -1, axis=1)
        quads = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([b, d, c], -1).reshape(-1, 3)])
        pole = k * (rings + 1)
        last = idx[-1]
        fan = np.stack([last, np.roll(last, -1), np.full(k, pole)], -1)
        return np.concatenate([quads, fan]).astype(np.int32)

    def jaw_angle(self, rigid: dict[str, np.ndarray] | None) -> float:
        """The jaw's angle (radians) from its rigid transform (a rotation about an x-parallel axis)."""
        if not rigid or "jaw" not in rigid:
            return 0.0
        m = np.asarray(rigid["jaw"])
        return float(np.arctan2(m[2, 1], m[1, 1]))

    def cavity(self, vertices: np.ndarray, angle: float) -> np.ndarray:
        """(K (R + 1) + 1, 3) the bag's vertices: the posed seam, the rings turned by their
        shares of the jaw ``angle``, the pole (turned by half of it)."""
        rim = np.asarray(vertices, dtype=np.float64)[self.rim]
        rings = self.rings.copy()
        if angle:
            a = self.shares * angle
            y, z = rings[..., 1] - self.pivot[1], rings[..., 2] - self.pivot[2]
            c, s = np.cos(a), np.sin(a)
            rings[..., 1] = self.pivot[1] + y * c - z * s
            rings[..., 2] = self.pivot[2] + y * s + z * c
        pole = self.pole.copy()
        if angle:
            a = 0.5 * angle
            y, z = pole[1] - self.pivot[1], pole[2] - self.pivot[2]
            pole[1:] = self.pivot[1:] + [y * np.cos(a) - z * np.sin(a), y * np.sin(a) + z * np.cos(a)]
        return np.vstack([rim, rings.reshape(-1, 3), pole[None]])


def _tongue(centre: np.ndarray, radii: np.ndarray, rings: int = 8, segments: int = 12) -> teeth.Mesh:
    """A tongue: an ellipsoid flattened below, its tip narrowing forwards (+z)."""
    theta = np.linspace(0.0, np.pi, rings + 1)
    phi = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    t, f = np.meshgrid(theta, phi, indexing="ij")
    x, y, z = np.sin(t) * np.cos(f), np.cos(t), np.sin(t) * np.sin(f)
    # poles on +-y would pinch the dorsum; put them front and back instead
    y, z = z, y
    narrow = 1.0 - 0.35 * np.clip(z, 0.0, 1.0) ** 2
    flat = np.where(y < 0, 0.45, 1.0)
    groove = 1.0 - 0.12 * np.exp(-(x / 0.25) ** 2) * (y > 0)
    pos = np.stack([x * radii[0] * narrow, y * radii[1] * flat * groove, z * radii[2]], -1).reshape(-1, 3) + centre
    idx = np.arange((rings + 1) * segments).reshape(rings + 1, segments)
    a, b = idx[:-1], np.roll(idx[:-1], -1, axis=1)
    c, d = idx[1:], np.roll(idx[1:], -1, axis=1)
    tris = np.concatenate([np.stack([a, c, b], -1).reshape(-1, 3), np.stack([b, c, d], -1).reshape(-1, 3)])
    normals = teeth.vertex_normals(pos, tris)
    if np.mean(np.einsum("ij,ij->i", normals, pos - centre)) < 0:
        tris, normals = tris[:, ::-1], -normals
    return teeth.Mesh(pos, normals, np.zeros(len(pos)), tris.astype(np.int32))
