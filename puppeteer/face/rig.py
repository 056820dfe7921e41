"""The face rig: a mesh, its muscles and every per-rig precomputation, and one call to pose it.

``FaceRig.solve`` is what a frame costs: levels in, vertices out, a pure function (nothing is
carried from one call to the next; only derived, level-independent data is cached). The rig holds
the cached derived data of paper 5: the candidate (muscle, vertex) pairs and the vertex-triangle
incidence matrix for the normals, and the wrinkle profiles of paper 4 (puppeteer.face.wrinkles),
raised after the parallel solve unless wrinkles are switched off (``wrinkles=False`` on the rig
or on one solve, for comparison renders and benchmarks).

A FaceState goes through the expression layer first (puppeteer.face.expressions): its emotion
and action-unit intensities become control levels, so every caller of ``solve`` gets them.
``frame`` returns what a renderer needs in one call: vertices, normals and the wrinkles' facet
weights for the shading fix.

More deformation stages (lip surface, jaw, eyelids) join the same parallel loop: build
them as ``puppeteer.face.solver.Stage`` subclasses and pass them as ``stages``; their controls are
appended to the rig's controls and their motion bounds widen the muscles' candidate pairs.

Stages with auxiliary points (the lips' control points) make the solve run over more points than
the mesh has vertices: the rig lays them out after the vertices (``solver.Layout``), binds every
stage to that layout, gives the muscles the auxiliary points' region flags, and returns only the
vertices. Points a stage carries (the lip vertices, on their surface) are settled once: the rig's
``mesh`` is the given mesh with those vertices where the carrying stage puts them at rest, so
``solve`` at all levels zero returns ``rig.mesh.vertices`` exactly.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from functools import cache
from typing import NamedTuple

import numpy as np

from puppeteer.errors import UserError, unknown_name
from puppeteer.face import geometry, solver
from puppeteer.face.controls import FaceState
from puppeteer.face.expressions import expression_layer
from puppeteer.face.mesh import REGION_NUMBER, FaceMesh, plain_tint
from puppeteer.face.muscles import MuscleSet, default_muscles, muscles_from_dict
from puppeteer.face.solver import DEFAULT_DC, Stage
from puppeteer.face.waters import MuscleStage
from puppeteer.face.wrinkles import WrinkleField

Levels = FaceState | Mapping[str, float] | Sequence[float] | np.ndarray


class Posed(NamedTuple):
    """One solved frame: (N, 3) vertices, (N, 3) unit normals, (N,) float32 facet weights."""

    vertices: np.ndarray
    normals: np.ndarray
    facets: np.ndarray


class FaceRig:
    """Mesh + muscles (+ later stages) with their precomputed pairs, incidence matrix and wrinkles.

    ``wrinkles`` is the rig's default for every solve (True: raise the muscles' wrinkles and
    bulges); ``solve(..., wrinkles=False)`` overrides it for one call.
    """

    def __init__(self, mesh: FaceMesh, muscles: MuscleSet, stages: Sequence[Stage] = (),
                 wrinkles: bool = True) -> None:
        self.muscles = muscles
        self.wrinkles = bool(wrinkles)
        n = mesh.n_vertices
        aux = [np.asarray(s.auxiliary(), dtype=np.float64).reshape(-1, 3) for s in stages]
        sizes = np.cumsum([n] + [len(a) for a in aux])
        rest = np.vstack([mesh.vertices, *aux]) if any(len(a) for a in aux) else np.array(mesh.vertices, np.float64)
        for stage, first, stop in zip(stages, sizes[:-1], sizes[1:]):
            stage.bind(solver.Layout(n, len(rest), slice(int(first), int(stop)), rest))
        for stage in stages:                    # carried points take their rest place
            stage.carry(rest)
            stage.finish(rest)
        rest.setflags(write=False)
        self.rest_points = rest
        self.n_auxiliary = len(rest) - n
        self.mesh = mesh = mesh if np.array_equal(rest[:n], mesh.vertices) else replace(mesh, vertices=rest[:n])
        lips = [mesh.subregions[n] for n in ("upper_lip", "lower_lip") if n in mesh.subregions]
        self.wrinkle_field = WrinkleField(muscles, mesh.vertices, mesh.triangles, mesh.region,
                                          np.logical_or.reduce(lips) if lips else None)
        extra = sum((self._padded(s.motion_bound()) for s in stages), np.zeros(len(rest)))
        skip = np.zeros(len(rest), dtype=bool)
        for stage in stages:
            skip[stage.carried()] = True
        aux_regions = np.vstack([np.zeros((0, muscles.regions.shape[1]), bool),
                                 *[s.auxiliary_regions() for s in stages]])
        self.muscle_stage = MuscleStage(muscles, rest, mesh.region, extra,
                                        aux_regions=aux_regions, skip=skip)
        self.stages: tuple[Stage, ...] = (self.muscle_stage, *stages)
        self.controls: tuple[str, ...] = tuple(n for s in self.stages for n in s.names)
        if len(set(self.controls)) != len(self.controls):
            raise ValueError("two stages drive a control of the same name")
        self.index = {name: i for i, name in enumerate(self.controls)}
        self.low = np.concatenate([s.low for s in self.stages])
        self.high = np.concatenate([s.high for s in self.stages])
        bounds = np.cumsum([0] + [len(s.names) for s in self.stages])
        self._blocks = [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:])]
        self.incidence = geometry.incidence(mesh.n_vertices, mesh.triangles)
        self._corners = geometry.corner_index(mesh.triangles)
        self._space_map: tuple[object, np.ndarray] | None = None

    def _padded(self, bound: np.ndarray) -> np.ndarray:
        """A stage's (N,) or (P,) motion bound as (P,) (auxiliary points it never sees: zero)."""
        out = np.zeros(len(self.rest_points))
        out[:len(bound)] = bound
        return out

    @property
    def n_pairs(self) -> int:
        """How many (muscle, vertex) pairs a step evaluates (after the cut-off)."""
        return self.muscle_stage.n_pairs

    def levels(self, state: Levels) -> np.ndarray:
        """(C,) levels in the order of ``controls``, validated (UserError for bad names or values)."""
        if isinstance(state, FaceState):
            if self._space_map is None or self._space_map[0] is not state.space:
                idx = np.array([state.space.index.get(n, -1) for n in self.controls], dtype=np.intp)
                self._space_map = (state.space, idx)
            idx = self._space_map[1]
            resolved = expression_layer(state.space).resolve(state) \
                if state.expressions or state.action_units else state.levels
            values = np.where(idx >= 0, resolved[idx] if len(idx) else 0.0, 0.0)
        elif isinstance(state, Mapping):
            values = np.zeros(len(self.controls))
            for name, level in state.items():
                if name not in self.index:
                    raise unknown_name("control", name, self.controls)
                values[self.index[name]] = self._number(name, level)
        else:
            try:
                values = np.asarray(state, dtype=np.float64)
            except (TypeError, ValueError):
                raise UserError(f"levels must be numbers, got {state!r}") from None
            if values.shape != (len(self.controls),):
                raise UserError(f"expected {len(self.controls)} levels (one per control), got shape {values.shape}")
        good = (values >= self.low) & (values <= self.high)     # False for NaN too: one test per frame
        if not good.all():
            if not np.all(np.isfinite(values)):
                i = int(np.flatnonzero(~np.isfinite(values))[0])
                raise UserError(f"level {float(values[i])} for {self.controls[i]} is not a number")
            i = int(np.flatnonzero(~good)[0])
            raise UserError(f"level {values[i]:g} for {self.controls[i]} is outside "
                            f"[{self.low[i]:g}, {self.high[i]:g}]")
        return values

    @staticmethod
    def _number(name: str, level: object) -> float:
        if isinstance(level, bool) or not isinstance(level, (int, float, np.floating, np.integer)) \
                or not math.isfinite(level):
            raise UserError(f"level {level!r} for {name} is not a number")
        return float(level)

    def solve(self, state: Levels, combine: str = "parallel", dc: float = DEFAULT_DC,
              out: np.ndarray | None = None, wrinkles: bool | None = None) -> np.ndarray:
        """(N, 3) float64 posed vertices for a FaceState, {name: level} or (C,) levels.

        A pure function of its arguments: the same levels give the same vertices bit for bit,
        whatever was solved before. ``combine`` is "parallel" (the paper's), "sequential" or
        "sum", ``dc`` the contraction step; ``out`` (N, 3) float64 may be given to reuse an array
        in a render loop; ``wrinkles`` None takes the rig's setting. Unknown names and levels
        outside a control's range raise UserError. Stages that couple their controls (the
        eyelids) see the coupled levels.
        """
        solver.check_combine(combine, dc)
        return self._solve(self.levels(state), combine, dc, out, wrinkles)

    def _solve(self, values: np.ndarray, combine: str, dc: float, out: np.ndarray | None,
               wrinkles: bool | None) -> np.ndarray:
        n = self.mesh.n_vertices
        if out is not None and (out.shape != (n, 3) or out.dtype != np.float64 or not out.flags.c_contiguous):
            raise ValueError(f"out must be a C-contiguous float64 array of shape {(n, 3)}")
        if not self.n_auxiliary:
            out = solver.combine(self.rest_points, self.stages, self._coupled(values), combine, dc, out)
        else:
            points = solver.combine(self.rest_points, self.stages, self._coupled(values), combine, dc,
                                    n_vertices=n)
            if out is None:
                out = points[:n]
            else:
                out[...] = points[:n]
        if self.wrinkles if wrinkles is None else wrinkles:
            self.wrinkle_field.apply(out, values[self._blocks[0]])
        return out

    def facets(self, state: Levels, wrinkles: bool | None = None) -> np.ndarray:
        """(N,) float32 facet weights of the wrinkles' inner feet (zeros with wrinkles off)."""
        return self._facets(self.levels(state), wrinkles)

    def _facets(self, values: np.ndarray, wrinkles: bool | None) -> np.ndarray:
        if not (self.wrinkles if wrinkles is None else wrinkles):
            return np.zeros(self.mesh.n_vertices, dtype=np.float32)
        return self.wrinkle_field.facets(values[self._blocks[0]])

    def frame(self, state: Levels, combine: str = "parallel", dc: float = DEFAULT_DC,
              out: np.ndarray | None = None, wrinkles: bool | None = None) -> Posed:
        """Vertices, normals and facet weights of one frame (``solve`` + ``normals`` + ``facets``)."""
        solver.check_combine(combine, dc)
        values = self.levels(state)
        vertices = self._solve(values, combine, dc, out, wrinkles)
        return Posed(vertices, self.normals(vertices), self._facets(values, wrinkles))

    def solved_levels(self, state: Levels) -> list[np.ndarray]:
        """Per-stage levels as solved: validated, then coupled by each stage (``Stage.couple``)."""
        return self._coupled(self.levels(state))

    def _coupled(self, values: np.ndarray) -> list[np.ndarray]:
        return [stage.couple(values[b]) for stage, b in zip(self.stages, self._blocks)]

    def solve_points(self, state: Levels, combine: str = "parallel", dc: float = DEFAULT_DC) -> np.ndarray:
        """(P, 3) every point of the solve, before the wrinkles: the vertices, then the stages'
        auxiliary points (in the order of ``rest_points``; the lip surface's control points)."""
        solver.check_combine(combine, dc)
        return solver.combine(self.rest_points, self.stages, self.solved_levels(state), combine, dc,
                              n_vertices=self.mesh.n_vertices)

    def rigid(self, state: Levels) -> dict[str, np.ndarray]:
        """(4, 4) transforms of the rigid parts that follow the stages (the lower teeth follow
        the jaw) for a state, by name; what the renderer needs besides the vertices."""
        out: dict[str, np.ndarray] = {}
        for stage, levels in zip(self.stages, self.solved_levels(state)):
            out.update(stage.rigid(levels))
        return out

    def normals(self, vertices: np.ndarray) -> np.ndarray:
        """(N, 3) unit area-weighted vertex normals of posed ``vertices``."""
        return geometry.vertex_normals(vertices, self.mesh.triangles, self.incidence, self._corners)


@cache
def default_rig(lod: int = 0) -> FaceRig:
    """The procedural default head at level of detail ``lod`` with configs/face/muscles.toml."""
    from puppeteer.face.head import build_head  # noqa: PLC0415 - the head build only when the default rig is made
    from puppeteer.face.stages import default_stages  # noqa: PLC0415 - the stages only when the default rig is made
    mesh = build_head(lod)
    return FaceRig(mesh, default_muscles(), default_stages(mesh))


# --- the rig as a JSON document (schema: docs/rig-json.md) --------------------------------------

RIG_FORMAT = "puppeteer-rig"
RIG_VERSION = 1


def rig_document(rig: FaceRig) -> dict:
    """The rig's mesh, regions and muscles as plain JSON-ready data (docs/rig-json.md)."""
    mesh = rig.mesh
    return {
        "format": RIG_FORMAT,
        "version": RIG_VERSION,
        "units": "cm",
        "axes": {"up": "+y", "out_of_face": "+z", "subject_right": "-x"},
        "mesh": {
            "lod": int(mesh.lod),
            "vertices": mesh.vertices.tolist(),
            "triangles": mesh.triangles.tolist(),
            "winding": "counter-clockwise seen from outside",
        },
        "regions": [{"number": REGION_NUMBER[name], "name": name, "first": first, "last": last,
                     "count": last - first + 1} for name, (first, last) in mesh.region_ranges.items()],
        "subregions": {name: np.flatnonzero(mask).tolist() for name, mask in mesh.subregions.items()},
        "landmarks": {name: np.asarray(p, dtype=float).tolist() for name, p in mesh.landmarks.items()},
        "muscles": rig.muscles.as_dicts(),
        "solver": {"combine": list(solver.COMBINE), "default_combine": "parallel", "dc": DEFAULT_DC},
    }


def rig_from_document(doc: dict, source: str = "<rig json>") -> FaceRig:
    """Rebuild a FaceRig from ``rig_document`` output (for tools and for checking the export)."""
    if not isinstance(doc, dict) or doc.get("format") != RIG_FORMAT:
        raise UserError(f"{source}: not a {RIG_FORMAT} document")
    if doc.get("version") != RIG_VERSION:
        raise UserError(f"{source}: rig version {doc.get('version')!r} is not supported; valid: {RIG_VERSION}")
    vertices = np.array(doc["mesh"]["vertices"], dtype=np.float64).reshape(-1, 3)
    region = np.zeros(len(vertices), dtype=np.int8)
    for entry in doc["regions"]:
        region[entry["first"]:entry["last"] + 1] = entry["number"]
    subregions = {}
    for name, idx in doc.get("subregions", {}).items():
        subregions[name] = np.zeros(len(vertices), dtype=bool)
        subregions[name][np.array(idx, dtype=np.intp)] = True
    mesh = FaceMesh(vertices=vertices, triangles=np.array(doc["mesh"]["triangles"], dtype=np.int32).reshape(-1, 3),
                    region=region, subregions=subregions, tint=plain_tint(len(vertices)),
                    landmarks={k: np.array(v, dtype=np.float64) for k, v in doc.get("landmarks", {}).items()},
                    lod=int(doc["mesh"].get("lod", 0)))
    table = {m["name"]: {k: v for k, v in m.items() if k != "name"} for m in doc["muscles"]}
    return FaceRig(mesh, muscles_from_dict({"muscle": table}, source))
