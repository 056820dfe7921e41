"""The eyelid stage: lid closing, levator, lid-gaze following and the eye squeeze, both eyes.

Controls (in the order of every ``amounts`` array): ``orbicularis_oculi_palpebralis_{right,left}``
(closing), ``levator_palpebrae_superioris_{right,left}`` (raising the upper lid, AU5),
``orbicularis_oculi_orbitalis_{right,left}`` (squeeze, AU6/AU7), ``blink`` (both lids' closing,
combined with each palpebralis by max) and ``gaze_x``, ``gaze_y`` (the eyes' direction in
[-1, 1], read for the lids that follow the eyes' pitch; the eyeballs themselves are drawn from the
same two controls by the renderer).

A step (``add_step``) has three parts:

1. The lids (``pose``, ``kernels.LidPose``): each margin's turn about the hinge is a number per
   lid that depends on the levels non-linearly (the closing must win over gaze and levator), and
   every lid vertex turns by its constant weight * shape times its lid's turn and moves off the
   hinge by its weight * rho gap times the closing; the sphincter's share on the lids (a
   horizontal pull, ``sphincter``) is added as a field at rest times the squeeze. That pose is a
   closed-form function of the levels, from the rest positions: nothing but this stage moves a
   lid vertex (the vector muscles are cut off from the eyelid regions). So it needs no stepping:
   the first step of a run (see the solver's ``target``) places all of it, from the pose at
   ``done`` to the pose at ``target``, and each lid vertex ends exactly at the pose of the final
   levels whatever dc or scheme (the reason for the solver's ``done`` and ``target``). Without a
   target it is stepped from ``done`` to ``done + amounts``, to the same end.
2. The sphincter off the lids (``sphincter``, ``kernels.SqueezeZone``): Waters' zone, evaluated at
   the current positions step by step like the vector muscles, so the two combine the paper's
   parallel way.
3. The eyeball (``kernels.EyeballGuard``): a vertex the squeeze could bring within the eyeball
   radius plus ``clearance`` of its eye centre and that would end the squeeze's last step there
   is pushed out radially (which keeps its elevation about the hinge, so lids never cross). The
   lid pose alone never goes inside (turns keep the distance from the centre; rho moves between
   the two margins' rest values), so only the squeeze needs the guard. It sees what the earlier
   stages added in this step; no later stage moves these vertices in the default rig.

``couple`` applies the paper's coupling (``coupling.couple``) before the solve.

Speed: per-vertex constants are precomputed into (3, n) arrays per kernel, and the lid pose costs
one evaluation per solve; a step is then a few scalar operations plus, while the squeeze
advances, about thirty numpy operations on the ~400 skin vertices of the sphincter zones.
"""

from __future__ import annotations

import math
import threading

import numpy as np

from puppeteer.face.eyelids import coupling, pose
from puppeteer.face.eyelids.config import LidConfig, default_config
from puppeteer.face.eyelids.geometry import adjacency, eye_lids, symmetrised
from puppeteer.face.geometry import boundary_vertices
from puppeteer.face.eyelids.kernels import EyeballGuard, LidPose, SqueezeZone
from puppeteer.face.eyelids.sphincter import zone
from puppeteer.face.eyes import SIDES, EyeModel
from puppeteer.face.mesh import FaceMesh
from puppeteer.face.solver import Stage

NAMES = ("orbicularis_oculi_palpebralis_right", "orbicularis_oculi_palpebralis_left",
         "levator_palpebrae_superioris_right", "levator_palpebrae_superioris_left",
         "orbicularis_oculi_orbitalis_right", "orbicularis_oculi_orbitalis_left",
         "blink", "gaze_x", "gaze_y")
CLOSE, LEVATOR, SQUEEZE, BLINK, GAZE_X, GAZE_Y = 0, 2, 4, 6, 7, 8


class EyelidStage(Stage):
    """Both eyes' lids and Orbicularis Oculi on one mesh, as a solver stage."""

    names = NAMES

    def __init__(self, mesh: FaceMesh, cfg: LidConfig | None = None, eyes: EyeModel | None = None) -> None:
        self.cfg = cfg = cfg or default_config()
        self.eyes = eyes or EyeModel.from_mesh(mesh)
        self.low = np.array([0.0] * 7 + [-1.0, -1.0])
        self.high = np.ones(len(NAMES))
        # only the squeeze's skin motion is stepped; every other control moves the closed-form
        # lid pose, placed whole in a run's first step
        self.stepped = np.zeros(len(NAMES), dtype=bool)
        self.stepped[SQUEEZE:SQUEEZE + 2] = True
        adj = adjacency(mesh.triangles, mesh.n_vertices)
        boundary = boundary_vertices(mesh.triangles, mesh.n_vertices)
        right, left = (eye_lids(mesh, side, cfg.falloff_power, adj, boundary) for side in SIDES)
        self.lids = list(symmetrised(right, left, mesh.vertices))
        self.zones = [zone(mesh, side, cfg) for side in SIDES]
        self.widest = (self.lids[0].widest, self.lids[1].widest)
        self.min_radius = self.eyes.radius + cfg.clearance
        self._build(mesh)
        self._memo: tuple | None = None
        self._rest = (np.zeros(len(NAMES)).tobytes(), np.zeros(4), np.zeros(2), np.zeros(2))
        self._lock = threading.Lock()
        self._pitches: dict[tuple[float, float], tuple[float, float]] = {}

    # -- precomputation -------------------------------------------------------------------------
    def _build(self, mesh: FaceMesh) -> None:
        """The kernels' index sets and per-vertex constants.

        Lid set: the lid vertices that turn (weight * shape > 0) or that the sphincter reaches;
        their share of the sphincter is a field at rest (``sphincter.Zone.displacement`` with
        their lid weight) that ``LidPose`` scales by the squeeze. Zone set: the other vertices
        the sphincters reach, evaluated at the current positions. Guard set: the vertices the
        squeeze could bring within the eyeball radius plus clearance of their eye centre.
        """
        cfg = self.cfg
        n = mesh.n_vertices
        slot = np.zeros(n, dtype=np.intp)             # 2 * eye + (0 upper, 1 lower)
        eye = np.full(n, -1, dtype=np.intp)
        turn = np.zeros(n)                            # weight * shape: radians per unit of turn
        lift = np.zeros(n)                            # weight * share * rho gap: cm per unit of closing
        handover = np.ones(n)                         # sphincter share: 1 - lid weight on the lids
        for e, lids in enumerate(self.lids):
            for k, (lid, share) in enumerate(((lids.upper, 1.0 - cfg.lower_share), (lids.lower, cfg.lower_share))):
                v = lid.vertices
                slot[v], eye[v] = 2 * e + k, e
                turn[v] = lid.weight * lid.shape
                lift[v] = lid.weight * share * lid.rho_gap
                handover[v] = 1.0 - lid.weight
        for e, z in enumerate(self.zones):
            eye[z.vertices] = e
        centres = np.array([lids.centre for lids in self.lids])
        zone_idx = np.concatenate([z.vertices for z in self.zones])
        on_lid = np.zeros(n, dtype=bool)
        for lids in self.lids:
            on_lid[lids.upper.vertices] = on_lid[lids.lower.vertices] = True
        in_zone = np.zeros(n, dtype=bool)
        in_zone[zone_idx] = True
        field = np.zeros((n, 3))                      # sphincter motion at rest per unit of squeeze
        for e, z in enumerate(self.zones):
            v = z.vertices[on_lid[z.vertices]]
            field[v] = z.displacement(mesh.vertices[v], 1.0, 1.0 - handover[v])
        moved = np.flatnonzero((turn > 0.0) | (lift != 0.0) | (on_lid & in_zone))
        self.lid_kernel = LidPose(moved, centres[eye[moved]], mesh.vertices[moved], slot[moved], eye[moved],
                                  turn[moved], lift[moved], field[moved])
        skin = zone_idx[~on_lid[zone_idx]]
        se = eye[skin]
        zs = [self.zones[e] for e in se]
        inv_lat = np.array([1.0 / z.lateral for z in zs])
        inv_med = np.array([1.0 / z.medial for z in zs])
        self.zone_kernel = SqueezeZone(
            skin, se, np.array([z.centre for z in zs]).reshape(-1, 2), 0.5 * (inv_lat + inv_med),
            np.array([z.side for z in zs]) * 0.5 * (inv_lat - inv_med), np.array([1.0 / z.vertical for z in zs]),
            np.array([z.inner for z in zs]), np.array([z.gain for z in zs]), np.array([z.bulge for z in zs]))
        self.zone_kernel.rest(np.ascontiguousarray(mesh.vertices, dtype=np.float64).reshape(-1))
        self.vertices = np.union1d(moved, zone_idx)
        squeeze_reach = np.zeros(n)                   # how far the sphincter can move each vertex
        squeeze_reach[skin] = max(z.gain * z.longest + z.bulge for z in self.zones)
        squeeze_reach[moved] = np.linalg.norm(field[moved], axis=1)       # a fixed field, squeeze <= 1
        # only the squeeze brings a vertex nearer its eye centre (turns about the hinge keep the
        # distance, the closing changes it by at most |lift|)
        rest = np.linalg.norm(mesh.vertices[zone_idx] - centres[eye[zone_idx]], axis=1)
        guard = zone_idx[rest - np.abs(lift[zone_idx]) - squeeze_reach[zone_idx] < self.min_radius]
        self.guard_kernel = EyeballGuard(guard, centres[eye[guard]], self.min_radius)
        pushed = np.zeros(n)
        pushed[guard] = squeeze_reach[guard]          # the push-out at most undoes the squeeze
        self._bound = self._motion_bound(mesh, centres, eye, turn, lift, squeeze_reach + pushed)

    def _motion_bound(self, mesh: FaceMesh, centres, eye, turn, lift, squeeze_reach) -> np.ndarray:
        """(N,) how far the stage can move each vertex: lid turns, rho changes, sphincter, guard."""
        cfg = self.cfg
        pitch = max(max(r.up, r.down) for r in (self.eyes.eyes[s].range for s in SIDES))
        largest_turn = (max(self.widest) + 2.0 * (cfg.levator_raise + math.radians(pitch)
                                                  + cfg.squeeze_upper + cfg.squeeze_lower))
        bound = np.zeros(mesh.n_vertices)
        lid = self.lid_kernel.vertices[self.lid_kernel.turn > 0.0]
        rel = mesh.vertices[lid] - centres[eye[lid]]
        rho = np.hypot(rel[:, 1], rel[:, 2])
        bound[lid] = largest_turn * turn[lid] * (rho + np.abs(lift[lid])) + np.abs(lift[lid])
        bound += squeeze_reach
        return bound

    def motion_bound(self) -> np.ndarray:
        return self._bound

    # -- levels ---------------------------------------------------------------------------------
    def couple(self, levels: np.ndarray) -> np.ndarray:
        """Closing and squeeze coupled per eye (paper 3.3); the blink folded into the closings."""
        lv = levels.tolist()
        right, left = coupling.couple(
            coupling.EyeLevels(lv[CLOSE], lv[SQUEEZE]), coupling.EyeLevels(lv[CLOSE + 1], lv[SQUEEZE + 1]),
            lv[BLINK], self.cfg.wink_other, self.cfg.wink_fade)
        lv[CLOSE], lv[CLOSE + 1] = right.close, left.close
        lv[SQUEEZE], lv[SQUEEZE + 1] = right.squeeze, left.squeeze
        lv[BLINK] = 0.0
        return np.array(lv)

    def _pose(self, levels: np.ndarray) -> tuple:
        """(key, (4,) lid turns [right upper, right lower, left upper, left lower], (2,) closings,
        (2,) squeezes) at ``levels``.

        A pure function of ``levels``; the last result is memoised (a step's end is the next
        step's start), which is derived data, never a solve's result.
        """
        key = levels.tobytes()
        memo = self._memo
        if memo is not None and memo[0] == key:
            return memo
        if key == self._rest[0]:
            return self._rest
        lv = levels.tolist()
        close = (max(lv[CLOSE], lv[BLINK]), max(lv[CLOSE + 1], lv[BLINK]))
        squeeze = lv[SQUEEZE:SQUEEZE + 2]
        turns = pose.coefficients(self.cfg, self.widest, close, lv[LEVATOR:LEVATOR + 2], squeeze,
                                  self._pitch(lv[GAZE_X], lv[GAZE_Y]))
        self._memo = memo = (key, turns, np.array(close), np.array(squeeze))
        return memo

    def _pitch(self, gaze_x: float, gaze_y: float) -> tuple[float, float]:
        """Each eye's pitch (radians, + up) for the gaze controls, as the eyeballs are drawn."""
        key = (gaze_x, gaze_y)
        found = self._pitches.get(key)
        if found is None:
            if len(self._pitches) > 256:
                self._pitches.clear()
            gaze = self.eyes.gaze_rotations(gaze_x, gaze_y)
            right, left = (math.radians(gaze[side].pitch) for side in SIDES)
            found = self._pitches[key] = (right, left)
        return found

    # -- the step -------------------------------------------------------------------------------
    def add_displacement(self, positions: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                         only: int | None = None) -> None:
        """One step from rest levels (``done`` = 0); see ``add_step``."""
        self.add_step(positions, np.zeros(len(NAMES)), amounts, delta, only)

    def add_step(self, positions: np.ndarray, done: np.ndarray, amounts: np.ndarray,
                 delta: np.ndarray, only: int | None = None, target: np.ndarray | None = None) -> None:
        """The lid pose in the first step of a run (all of it, from ``done`` to ``target``), or
        stepped from ``done`` to ``done + amounts`` when no target is given; then the squeeze,
        and the eyeball guard in the step that ends the squeeze (every step without a target).

        A run's first step is the one where every control that advances starts from 0 (the
        first step of a parallel solve, of each control in the sequential and sum schemes).
        Only the squeeze moves a vertex nearer an eyeball and nothing else moves these vertices
        afterwards, so guarding once, after its last increment, keeps the final face outside.
        """
        self._step(positions, done, amounts, delta, target, self.zone_kernel)

    def add_rest_step(self, rest: np.ndarray, done: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                      only: int | None = None, target: np.ndarray | None = None) -> None:
        """As ``add_step``, with the squeeze of the skin around the lids taken from its field at
        rest (linear in the increments there)."""
        self._step(rest, done, amounts, delta, target, self.zone_kernel.at_rest)

    def _step(self, positions, done, amounts, delta, target, squeeze) -> None:
        steps = amounts.tolist()
        if not any(steps):
            return
        flat = delta.reshape(-1)
        squeezing = steps[SQUEEZE] or steps[SQUEEZE + 1]
        with self._lock:
            if target is None:
                self.lid_kernel(self._pose(done), self._pose(done + amounts), flat)
            elif not any(d for d, a in zip(done.tolist(), steps) if a):
                self.lid_kernel(self._pose(done), self._pose(np.asarray(target, dtype=np.float64)), flat)
            if squeezing:
                points = positions.reshape(-1)
                squeeze(points, amounts[SQUEEZE:SQUEEZE + 2], flat)
                if target is None or self._squeeze_ends(done, steps, target):
                    self.guard_kernel(points, flat)

    @staticmethod
    def _squeeze_ends(done: np.ndarray, steps: list[float], target: np.ndarray) -> bool:
        """Whether this step takes both squeezes to their targets (the last that moves the skin)."""
        d, t = done.tolist(), target.tolist()
        return all(abs(d[j] + steps[j] - t[j]) <= 1e-9 for j in (SQUEEZE, SQUEEZE + 1))


def eyelid_stage(mesh: FaceMesh) -> EyelidStage:
    """The factory registered in ``puppeteer.face.stages``."""
    return EyelidStage(mesh)
