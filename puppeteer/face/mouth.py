"""The mouth as one solver stage: the lip surface (2.2), Orbicularis Oris (3.2) and the jaw (3.4).

One stage, because the three share everything that matters: the lip surface's control points
are this stage's auxiliary points (the vector muscles, the pucker and the jaw move them like
vertices, in the same parallel loop), the lip vertices are carried by that surface, and the
jaw's one-third rule and the pucker's ellipse are both stated per place on the lips, in the
surface's (u, v). Controls: ``orbicularis_oris`` and ``jaw_open``, both in [0, 1].

Per step: the pucker adds o times its fixed field (``oris.pucker``) to the control points and to
the skin round the lips; the jaw turns every point it reaches about its axis by its share of
the step's angle, at the point's current position; then ``carry`` sets the lip vertices from
the control points' displacement (one product with the fixed basis matrix) and mixes the
hand-over band between surface and skin. The lip vertices themselves are never moved by any
stage directly (the muscle stage skips them). At the end (``finish``) the lips are placed from
the final control points, thinned and pressed onto the teeth as far as the mouth corners have
been pulled apart (``lip_stretch``).
"""

from __future__ import annotations

import numpy as np

from puppeteer.face.jaw import RADIUS_SLACK, Jaw
from puppeteer.face.lip_stretch import LipStretch
from puppeteer.face.lips import LipSurface
from puppeteer.face.mesh import FaceMesh
from puppeteer.face.mouth_config import MouthConfig, default_config
from puppeteer.face.mouth_frame import MouthFrame
from puppeteer.face.oris import pucker
from puppeteer.face.solver import Layout, Stage

NAMES = ("orbicularis_oris", "jaw_open")
LANDMARKS = ("mouth_corner_right", "mouth_corner_left", "upper_lip_inner", "lower_lip_inner",
             "jaw_pivot_right", "jaw_pivot_left", "chin")


class MouthStage(Stage):
    """Lip surface, pucker and jaw of one mesh."""

    names = NAMES
    sees_auxiliary = True

    def __init__(self, mesh: FaceMesh, config: MouthConfig | None = None) -> None:
        self.config = config or default_config()
        self.low = np.zeros(2)
        self.high = np.ones(2)
        self.frame = MouthFrame.from_landmarks(mesh.landmarks)
        self.surface = LipSurface(mesh, self.frame, self.config.lips)
        self.jaw = Jaw.from_mesh(mesh.landmarks, self.frame, self.config.jaw)
        self.stretch = LipStretch(self.surface, self.frame, self.config.stretch)
        self.region = np.asarray(mesh.region)
        self._layout: Layout | None = None
        self._turns: dict[float, tuple] = {}

    # -- the layout --------------------------------------------------------------------------

    def auxiliary(self) -> np.ndarray:
        return self.surface.rest_controls

    def auxiliary_regions(self) -> np.ndarray:
        return self.surface.control_regions(self.region)

    def bind(self, layout: Layout) -> None:
        self._layout = layout
        n, surface = layout.n_vertices, self.surface
        self.controls = np.arange(layout.own.start, layout.own.stop)
        rest = np.asarray(layout.rest)
        uv = np.full((layout.n_points, 2), np.inf)
        face = np.flatnonzero(self.region != 11)
        uv[face] = surface.coords.uv(rest[face])
        uv[self.controls] = surface.control_uv
        nu = np.zeros(layout.n_points)
        known = np.isfinite(uv[:, 1])
        nu[known] = surface.coords.nu_of_u(uv[known, 0])
        v = uv[:, 1]
        lips = surface.vertices[surface.lips]
        free = np.ones(layout.n_points, dtype=bool)
        free[lips] = False                        # carried whole: no stage moves them directly
        free[n:] = False
        free[self.controls] = True
        share = np.zeros(layout.n_points)
        share[free] = self.jaw.share(rest[free], nu[free], np.where(known[free], v[free], np.inf))
        self.jaw_points = np.flatnonzero(share > 1e-9)
        self.jaw_share = share[self.jaw_points]
        field = np.zeros((layout.n_points, 3))
        near = free & known & (v < self.config.oris.skin_fade[1])
        field[near] = pucker(rest[near], nu[near], v[near], surface.coords, self.config.oris)
        self.oris_points = np.flatnonzero(np.abs(field).max(axis=1) > 0.0)
        self.oris_field = field[self.oris_points]
        # carrying: the hand-over band every step (the muscles and the jaw read it), mixing its
        # own displacement in; the lips proper once, at the end (no stage reads them)
        self.carried_points = surface.vertices
        band = ~surface.lips
        self._lips_flat = _flat(surface.vertices[surface.lips])
        self._lips_matrix = np.ascontiguousarray(surface.basis[surface.lips])
        self._band_flat = _flat(surface.vertices[band])
        self._band_matrix = np.ascontiguousarray(surface.basis[band] * surface.weight[band, None])
        self._band_keep = np.ascontiguousarray(1.0 - surface.weight[band, None])
        # the thinning of both sides at once: (2, 3 A) controls' and (2, 3 B) the band's fields
        self._stretch_controls = self.stretch.field.reshape(2, -1)
        self._stretch_band = np.stack([(self._band_matrix @ side).reshape(-1) for side in self.stretch.field])
        self._controls = slice(layout.own.start, layout.own.stop)
        # per step: flat indices of the jaw points' y and z (one (2, J) block), the pucker's x, y, z
        self._jaw_yz = np.concatenate([3 * self.jaw_points + 1, 3 * self.jaw_points + 2])
        self._jaw_share = self.jaw_share.astype(np.float32)
        self._pivot_yz = self.jaw.pivot[1:, None]
        self._oris_flat = _flat(self.oris_points)
        self._oris_field = self.oris_field.ravel()
        self._bound = self._motion_bound(rest)

    def _motion_bound(self, rest: np.ndarray) -> np.ndarray:
        """Jaw: its share of the largest angle times the radius (plus slack) and of the glide;
        pucker: its field. Carried points move with the surface, which the muscles also drive
        through the control points: no finite bound (the muscles skip the lips proper and keep
        every pair of the hand-over band)."""
        bound = np.zeros(len(rest))
        radius = self.jaw.radius(rest[self.jaw_points]) + RADIUS_SLACK
        bound[self.jaw_points] += self.jaw_share * (self.jaw.max_angle * radius + self.jaw.params.glide)
        bound[self.oris_points] += np.linalg.norm(self.oris_field, axis=1)
        bound[self.surface.vertices] = np.inf          # carried: they move as the surface does
        return bound

    # -- the Stage interface -------------------------------------------------------------------

    def motion_bound(self) -> np.ndarray:
        if self._layout is None:
            raise RuntimeError("MouthStage.motion_bound before bind")
        return self._bound

    def carried(self) -> np.ndarray:
        return self.surface.vertices[self.surface.lips]

    def carry(self, delta: np.ndarray) -> None:
        """A step: the hand-over band from the control points' displacement and its own."""
        flat = delta.reshape(-1)
        controls = delta[self._controls]
        band = self._band_matrix @ controls + self._band_keep * flat.take(self._band_flat).reshape(-1, 3)
        flat[self._band_flat] = band.reshape(-1)

    def finish(self, points: np.ndarray) -> None:
        """The lips proper: the surface of the final control points, thinned as far as the
        mouth is stretched (``lip_stretch``: the controls and the hand-over band move by the
        fitted field times the share, as if the surface had taken one more step)."""
        controls = points[self._controls]
        shares = self.stretch.shares(controls)
        if shares.any():
            controls += (shares @ self._stretch_controls).reshape(-1, 3)
            flat = points.reshape(-1)
            flat[self._band_flat] += shares @ self._stretch_band
        points.reshape(-1)[self._lips_flat] = (self._lips_matrix @ controls).reshape(-1)

    def add_displacement(self, positions: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                         only: int | None = None) -> None:
        """Pucker: a fixed field times the increment. Jaw: each point turned about the axis by
        its share of the increment's angle, from its current y and z, and slid forwards by its
        share of the glide (sines in float32, as the muscles' fall-off: the angles are small
        and the error stays below 1e-6 cm)."""
        self._move(positions, amounts, delta, None)

    def add_step(self, positions: np.ndarray, done: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                 only: int | None = None, target: np.ndarray | None = None) -> None:
        self._move(positions, amounts, delta, None)

    def add_rest_step(self, rest: np.ndarray, done: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                      only: int | None = None, target: np.ndarray | None = None) -> None:
        """As ``add_step``; from the rest positions the stage was bound to (the rig's read-only
        array), the jaw's motion for an increment is rig data, kept with its sines."""
        self._move(rest, amounts, delta, rest if self._layout is not None and rest is self._layout.rest else None)

    def _move(self, positions: np.ndarray, amounts: np.ndarray, delta: np.ndarray, rest: np.ndarray | None) -> None:
        oo, jaw = amounts.tolist()
        flat = delta.reshape(-1)
        if oo:
            flat[self._oris_flat] += oo * self._oris_field
        if jaw:
            if rest is None:
                flat[self._jaw_yz] += self._jaw_motion(positions, jaw)
            else:
                turn = self._turn(jaw)
                if len(turn) == 3:
                    turn = self._turns[jaw] = (*turn, self._jaw_motion(rest, jaw))
                flat[self._jaw_yz] += turn[3]

    def _jaw_motion(self, positions: np.ndarray, jaw: float) -> np.ndarray:
        """(2 J,) the jaw points' y and z motion for increment ``jaw`` from ``positions``."""
        yz = positions.reshape(-1).take(self._jaw_yz, mode="wrap").reshape(2, -1)
        yz -= self._pivot_yz
        s, c1, glide = self._turn(jaw)[:3]
        d = yz * c1                                              # (cos - 1) (y, z)
        d[0] -= s * yz[1]
        d[1] += s * yz[0]
        d[1] += glide
        return d.reshape(-1)

    def _turn(self, jaw: float) -> tuple[np.ndarray, ...]:
        """sin, cos - 1 (without cancellation) of every jaw point's angle for an increment, and
        its glide; the same few increments recur (dc, and each level's last step), so they are
        kept (derived from the increment alone, never from a solve's state). Computed in float32,
        kept widened to float64 (exactly), so that the step's products do not mix types; a
        fourth entry, once a step from rest has needed it, is the motion from rest."""
        found = self._turns.get(jaw)
        if found is None:
            angle = self._jaw_share * np.float32(jaw * self.jaw.max_angle)
            h = np.sin(angle * np.float32(0.5))
            found = tuple(np.asarray(x, dtype=np.float64) for x in (
                np.sin(angle), np.float32(-2.0) * h * h, self._jaw_share * np.float32(jaw * self.jaw.params.glide)))
            if len(self._turns) > 16:
                self._turns.clear()
            self._turns[jaw] = found
        return found

    def rigid(self, levels: np.ndarray) -> dict[str, np.ndarray]:
        return {"jaw": self.jaw.transform(float(levels[1]))}

    def jaw_angle(self, level: float) -> float:
        """Radians the jaw turns at ``jaw_open`` = level."""
        return float(level) * self.jaw.max_angle


def _flat(rows: np.ndarray) -> np.ndarray:
    """(3 R,) flat indices of the x, y, z of ``rows`` in a C-contiguous (P, 3) array."""
    return (3 * np.asarray(rows, dtype=np.intp)[:, None] + np.arange(3)).reshape(-1)


def mouth_stage(mesh: FaceMesh) -> MouthStage | None:
    """The default rig's mouth for ``mesh``, or None when it lacks the landmarks or lip regions."""
    lips = mesh.subregions.get("upper_lip")
    if any(name not in mesh.landmarks for name in LANDMARKS) or lips is None or not lips.any():
        return None
    return MouthStage(mesh)

