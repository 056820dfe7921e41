"""Measure the solver, and reproduce the paper's Table 1 (section 5) as measured ratios.

Two measurements, each as the median and spread (p10-p90) of many timed runs, all variants of one
measurement interleaved run by run so that machine noise hits them alike:

- ``solve_rows``: the full frame (every control of the rig at 0.5: the vector muscles and the
  other stages', lips, jaw, eyelids; parallel scheme, wrinkles and bulges of paper 4, vertex
  normals) per level of detail, with the cost per vertex to show how it scales, and the same
  frame without wrinkles beside it (``wrinkles=False`` measures only that).
- ``table1_rows``: the paper's three rows on the default head, written in one plain style (a
  Python loop over steps and muscles, numpy over the vertices of one muscle) so that their ratios
  are fair, plus the project's own solver:

  (a) before: every triangle corner (3 M of them, unindexed, as a polygon soup) tested against
      every muscle, with a square root, a division and an arc cosine in the zone test; corner
      normals averaged per corner over the triangles of its vertex;
  (b) cut-off: the same, but only the corners in the muscle's flagged regions;
  (c) all section 5 improvements: indexed vertices (each displaced once, normals once per vertex)
      and the zone test on squared lengths with multiplications; roots and arc cosines only for
      the vertices found inside;
  (d) this project: ``FaceRig.solve`` + ``FaceRig.normals`` (precomputed pairs, one vectorised
      step over all pairs), the vector muscles only and without wrinkles, so that all four
      compute the same face.

The paper's frame rates include drawing on a 2003 GPU; ours time the deformation alone, so the
ratios show what the techniques buy on the computation they change.
"""

from __future__ import annotations

import gc
import math
import os
import platform
import time
from collections.abc import Callable, Mapping

import numpy as np
import scipy.sparse as sp

from puppeteer.face import geometry
from puppeteer.face.rig import FaceRig
from puppeteer.face.solver import DEFAULT_DC, schedule
from puppeteer.face.waters import region_ranges

PAPER_FPS = {"before": 20.5, "cut-off": 30.5, "all-5": 35.0}
LEVEL = 0.5


def time_interleaved(variants: Mapping[str, Callable[[], object]], repeat: int, warmup: int = 2) -> dict[str, np.ndarray]:
    """Seconds per call of each variant, ``repeat`` rounds, one call of each per round."""
    for _ in range(warmup):
        for fn in variants.values():
            fn()
    times = {name: np.empty(repeat) for name in variants}
    enabled = gc.isenabled()
    gc.disable()
    try:
        for i in range(repeat):
            for name, fn in variants.items():
                start = time.perf_counter()
                fn()
                times[name][i] = time.perf_counter() - start
    finally:
        if enabled:
            gc.enable()
    return times


def spread(seconds: np.ndarray) -> dict[str, float]:
    """Median and p10/p90 in milliseconds."""
    p10, p50, p90 = np.percentile(seconds, [10, 50, 90]) * 1e3
    return {"median_ms": float(p50), "p10_ms": float(p10), "p90_ms": float(p90)}


def machine() -> dict:
    return {"cpus": os.cpu_count(), "python": platform.python_version(), "numpy": np.__version__,
            "processor": platform.processor() or platform.machine()}


# --- the full solve per level of detail --------------------------------------------------------

def solve_rows(rigs: list[FaceRig], repeat: int, wrinkles: bool = True) -> list[dict]:
    """One row per rig: full-frame time (solve + normals) and its parts, and the cost per vertex.

    With ``wrinkles`` the frame includes them and ``no_wrinkles_median_ms`` is the same frame
    without; otherwise only the frame without wrinkles is timed.
    """
    rows = []
    for rig in rigs:
        levels = np.full(len(rig.controls), LEVEL)
        out = np.empty_like(rig.mesh.vertices)
        posed = rig.solve(levels, out=out, wrinkles=wrinkles)
        variants = {
            "frame": lambda: rig.normals(rig.solve(levels, out=out, wrinkles=wrinkles)),
            "solve": lambda: rig.solve(levels, out=out, wrinkles=wrinkles),
            "normals": lambda: rig.normals(posed),
        }
        if wrinkles:
            variants["plain"] = lambda: rig.normals(rig.solve(levels, out=out, wrinkles=False))
        times = time_interleaved(variants, repeat)
        row = {"lod": int(rig.mesh.lod), "vertices": rig.mesh.n_vertices, "triangles": rig.mesh.n_triangles,
               "muscles": len(rig.muscles), "controls": len(rig.controls),
               "auxiliary_points": rig.n_auxiliary, "pairs": rig.n_pairs, "wrinkles": wrinkles,
               "wrinkle_pairs": rig.wrinkle_field.size if wrinkles else 0,
               **spread(times["frame"]),
               "solve_median_ms": float(np.median(times["solve"]) * 1e3),
               "normals_median_ms": float(np.median(times["normals"]) * 1e3)}
        if wrinkles:
            row["no_wrinkles_median_ms"] = float(np.median(times["plain"]) * 1e3)
        row["us_per_vertex"] = row["median_ms"] * 1e3 / row["vertices"]
        rows.append(row)
    return rows


# --- Table 1: three plain implementations of the same frame -------------------------------------

class PlainFrames:
    """The paper's three implementation stages, same formulas and steps as the solver."""

    def __init__(self, rig: FaceRig, dc: float = DEFAULT_DC) -> None:
        mesh, ms = rig.mesh, rig.muscles
        self.mesh, self.ms = mesh, ms
        self.plan = schedule(np.full(len(ms), LEVEL), dc)
        self.axis = ms.v2 - ms.v1
        self.axis_len = np.linalg.norm(self.axis, axis=1)
        self.cos2 = np.cos(ms.omega) ** 2
        tri = mesh.triangles
        # Polygon soup: corners ordered by the region of their vertex, so a region is one slice.
        corner_vertex = tri.reshape(-1)
        self.order = np.argsort(mesh.region[corner_vertex], kind="stable")
        self.corner_vertex = corner_vertex[self.order]
        self.corner_rest = mesh.vertices[self.corner_vertex]
        self.corner_ranges = region_ranges(mesh.region[self.corner_vertex], ms.regions.shape[1])
        self.vertex_ranges = region_ranges(mesh.region, ms.regions.shape[1])
        # Corner normals averaged per corner: corner c sums the normals of all triangles of its vertex.
        inc = rig.incidence.tocsr()
        self.corner_normal_matrix = sp.csr_matrix(inc[self.corner_vertex])
        self.flagged = [np.flatnonzero(ms.regions[m]) for m in range(len(ms))]

    # (a) and (b) share the per-corner arithmetic with roots, divisions and arc cosines.
    def _corner_displacement(self, p: np.ndarray, m: int, amount: float) -> np.ndarray:
        ms = self.ms
        d = ms.v1[m] - p
        dist = np.sqrt(np.einsum("ij,ij->i", d, d))
        cos_a = -(d @ self.axis[m]) / (self.axis_len[m] * np.maximum(dist, 1e-300))
        alpha = np.arccos(np.clip(cos_a, -1.0, 1.0))
        inside = (dist <= ms.rf[m]) & (alpha <= ms.omega[m])
        radial = np.where(dist <= ms.rs[m], np.cos((1.0 - dist / ms.rs[m]) * np.pi / 2),
                          np.cos((dist - ms.rs[m]) / (ms.rf[m] - ms.rs[m]) * np.pi / 2))
        angular = np.cos(alpha) * np.cos(alpha / ms.omega[m] * np.pi / 2)
        scale = np.where(inside, amount * ms.k[m] * angular * radial / np.maximum(dist, 1e-300), 0.0)
        return d * scale[:, None]

    def _corner_normals(self, corners: np.ndarray) -> np.ndarray:
        by_triangle = np.empty_like(corners)
        by_triangle[self.order] = corners
        faces = geometry.face_normals(by_triangle, np.arange(len(corners)).reshape(-1, 3), unit=False)
        n = self.corner_normal_matrix @ faces
        return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-20)

    def before(self) -> tuple[np.ndarray, np.ndarray]:
        corners = self.corner_rest.copy()
        for step in self.plan:
            delta = np.zeros_like(corners)
            for m, amount in enumerate(step):
                if amount:
                    delta += self._corner_displacement(corners, m, amount)
            corners += delta
        return corners, self._corner_normals(corners)

    def cutoff(self) -> tuple[np.ndarray, np.ndarray]:
        corners = self.corner_rest.copy()
        for step in self.plan:
            delta = np.zeros_like(corners)
            for m, amount in enumerate(step):
                if amount:
                    for r in self.flagged[m]:
                        a, b = self.corner_ranges[r]
                        delta[a:b] += self._corner_displacement(corners[a:b], m, amount)
            corners += delta
        return corners, self._corner_normals(corners)

    def all_improvements(self) -> tuple[np.ndarray, np.ndarray]:
        ms = self.ms
        vertices = self.mesh.vertices.copy()
        for step in self.plan:
            delta = np.zeros_like(vertices)
            for m, amount in enumerate(step):
                if not amount:
                    continue
                for r in self.flagged[m]:
                    a, b = self.vertex_ranges[r]
                    d = ms.v1[m] - vertices[a:b]
                    d2 = np.einsum("ij,ij->i", d, d)
                    dot = -(d @ self.axis[m])
                    inside = (d2 <= ms.rf[m] ** 2) & (dot >= 0.0) & (
                        dot * dot >= self.cos2[m] * self.axis_len[m] ** 2 * d2)
                    idx = np.flatnonzero(inside)
                    if not len(idx):
                        continue
                    d, dist = d[idx], np.sqrt(d2[idx])
                    alpha = np.arccos(np.minimum(dot[idx] / (self.axis_len[m] * np.maximum(dist, 1e-300)), 1.0))
                    radial = np.where(dist <= ms.rs[m], np.cos((1.0 - dist / ms.rs[m]) * np.pi / 2),
                                      np.cos((dist - ms.rs[m]) / (ms.rf[m] - ms.rs[m]) * np.pi / 2))
                    angular = np.cos(alpha) * np.cos(alpha / ms.omega[m] * np.pi / 2)
                    scale = amount * ms.k[m] * angular * radial / np.maximum(dist, 1e-300)
                    delta[a + idx] += d * scale[:, None]
            vertices += delta
        return vertices, geometry.vertex_normals(vertices, self.mesh.triangles)


def table1_rows(rig: FaceRig, repeat: int) -> dict:
    """Time the four rows, check they compute the same face, and set them beside the paper."""
    plain = PlainFrames(rig)
    # the paper's rows move the vector muscles only, so the project's row does the same here
    levels = np.zeros(len(rig.controls))
    levels[[rig.index[name] for name in rig.muscles.names]] = LEVEL
    out = np.empty_like(rig.mesh.vertices)

    def project() -> tuple[np.ndarray, np.ndarray]:
        vertices = rig.solve(levels, out=out, wrinkles=False)
        return vertices, rig.normals(vertices)

    variants = {"before": plain.before, "cut-off": plain.cutoff, "all-5": plain.all_improvements,
                "project": project}
    results = {name: fn() for name, fn in variants.items()}
    reference_corners = results["all-5"][0][plain.corner_vertex]
    # The project's lips follow the B-spline surface that the muscles move (paper 2.2), so there
    # (and in the thin band that blends it into the skin) it differs from direct displacement.
    mesh = rig.mesh
    lips = mesh.subregions.get("upper_lip", np.zeros(mesh.n_vertices, bool)) | \
        mesh.subregions.get("lower_lip", np.zeros(mesh.n_vertices, bool))
    away = np.ones(mesh.n_vertices, bool)
    if lips.any():
        from scipy.spatial import cKDTree  # noqa: PLC0415 - scipy.spatial only for the bench's projection
        away = cKDTree(mesh.vertices[lips]).query(mesh.vertices)[0] > 0.8
    agreement = max(float(np.abs(results["cut-off"][0] - reference_corners).max()),
                    float(np.abs(results["project"][0] - results["all-5"][0])[away].max()))
    # (a) has no cut-off, so it differs wherever a zone reaches past its muscle's flagged regions.
    uncut = float(np.abs(results["before"][0] - reference_corners).max())
    times = time_interleaved(variants, repeat)
    base = float(np.median(times["before"]))
    labels = {"before": "(a) before: every corner, roots and divisions",
              "cut-off": "(b) with the region cut-off",
              "all-5": "(c) all section 5 improvements (indexed, squared tests)",
              "project": "(d) this project's vectorised solver"}
    rows = []
    for name in variants:
        median = float(np.median(times[name]))
        row = {"name": name, "label": labels[name], **spread(times[name]), "fps": 1.0 / median,
               "ratio": base / median}
        if name in PAPER_FPS:
            row["paper_fps"] = PAPER_FPS[name]
            row["paper_ratio"] = PAPER_FPS[name] / PAPER_FPS["before"]
        rows.append(row)
    return {"vertices": rig.mesh.n_vertices, "corners": 3 * rig.mesh.n_triangles, "rows": rows,
            "agreement_cm": agreement, "before_differs_cm": uncut}


def run(rigs: list[FaceRig], repeat: int, table_rig: FaceRig | None = None, wrinkles: bool = True) -> dict:
    """Everything ``puppeteer bench`` reports, as one dict."""
    table_rig = table_rig or rigs[0]
    return {"machine": machine(), "repeat": repeat, "level": LEVEL, "combine": "parallel",
            "dc": DEFAULT_DC, "wrinkles": wrinkles, "solve": solve_rows(rigs, repeat, wrinkles),
            "table1": table1_rows(table_rig, max(5, math.ceil(repeat / 4)))}
