"""A plain, per-vertex implementation of the Waters muscles and the three schemes, to check against.

Loops, square roots and arc cosines, written straight from the formulas of the paper's 3.1 (in
the continuous form of docs/paper-map.md, correction 1) and from the scheme descriptions in ``puppeteer.face.solver``.
Nothing here is fast or clever on purpose: the vectorised solver must agree with it to 1e-5.
Also here: small synthetic region-ordered meshes and random muscle sets to run both on.
"""

from __future__ import annotations

import math

import numpy as np

from puppeteer.face.mesh import REGIONS, FaceMesh, SUBREGIONS, plain_tint
from puppeteer.face.muscles import MuscleSet


def waters(p, v1, v2, omega, rs, rf, k, c):
    """Displacement (dx, dy, dz) of point p by one muscle at contraction increment c."""
    to_v1 = [v1[i] - p[i] for i in range(3)]
    dist = math.sqrt(sum(x * x for x in to_v1))
    if dist > rf or dist == 0.0:
        return (0.0, 0.0, 0.0)
    axis = [v2[i] - v1[i] for i in range(3)]
    axis_len = math.sqrt(sum(x * x for x in axis))
    cos_alpha = sum(axis[i] * (p[i] - v1[i]) for i in range(3)) / (axis_len * dist)
    alpha = math.acos(max(-1.0, min(1.0, cos_alpha)))
    if alpha > omega:
        return (0.0, 0.0, 0.0)
    if dist <= rs:
        radial = math.cos((1.0 - dist / rs) * math.pi / 2)
    else:
        radial = math.cos((dist - rs) / (rf - rs) * math.pi / 2)
    angular = math.cos(alpha) * math.cos(alpha / omega * math.pi / 2)
    scale = c * k * angular * radial / dist
    return tuple(scale * x for x in to_v1)


def increments(level, dc):
    """The contraction steps of one muscle: dc each until the level is reached."""
    out, remaining = [], level
    while remaining > 1e-12:
        step = min(dc, remaining)
        out.append(step)
        remaining -= step
    return out


def _muscle(muscles: MuscleSet, m: int) -> tuple[list[float], list[float], float, float, float, float]:
    return (muscles.v1[m].tolist(), muscles.v2[m].tolist(), float(muscles.omega[m]),
            float(muscles.rs[m]), float(muscles.rf[m]), float(muscles.k[m]))


def _affects(muscles: MuscleSet, m: int, region_number: int, use_regions: bool) -> bool:
    return (not use_regions) or bool(muscles.regions[m][region_number - 1])


def solve(vertices, region, muscles: MuscleSet, levels, combine="parallel", dc=0.2, use_regions=True):
    """(N, 3) array of posed vertices, one vertex and one muscle at a time."""
    rest = [list(map(float, v)) for v in vertices]
    region = [int(r) for r in region]
    levels = [float(x) for x in levels]
    k_count = len(muscles)
    if combine == "parallel":
        current = [v[:] for v in rest]
        plans = [increments(levels[m], dc) for m in range(k_count)]
        for s in range(max((len(p) for p in plans), default=0)):
            moves = []
            for i, p in enumerate(current):
                total = [0.0, 0.0, 0.0]
                for m in range(k_count):
                    if s < len(plans[m]) and _affects(muscles, m, region[i], use_regions):
                        d = waters(p, *_muscle(muscles, m), plans[m][s])
                        total = [total[j] + d[j] for j in range(3)]
                moves.append(total)
            current = [[p[j] + d[j] for j in range(3)] for p, d in zip(current, moves)]
        return np.array(current)
    if combine == "sequential":
        current = [v[:] for v in rest]
        for m in range(k_count):
            for c in increments(levels[m], dc):
                for i, p in enumerate(current):
                    if _affects(muscles, m, region[i], use_regions):
                        d = waters(p, *_muscle(muscles, m), c)
                        current[i] = [p[j] + d[j] for j in range(3)]
        return np.array(current)
    if combine == "sum":
        result = [v[:] for v in rest]
        for m in range(k_count):
            for i, start in enumerate(rest):
                if not _affects(muscles, m, region[i], use_regions):
                    continue
                p = start[:]
                for c in increments(levels[m], dc):
                    d = waters(p, *_muscle(muscles, m), c)
                    p = [p[j] + d[j] for j in range(3)]
                result[i] = [result[i][j] + p[j] - start[j] for j in range(3)]
        return np.array(result)
    raise ValueError(f"unknown scheme {combine!r}")


# --- reference inputs ------------------------------------------------------------------------------

def synthetic_face(nx: int = 16, ny: int = 14, width: float = 14.0, height: float = 16.0,
                   bulge: float = 3.0, lod: int = 0) -> FaceMesh:
    """A curved grid patch split into the eleven regions and stored region-ordered, like the head.

    Columns left of the middle are the subject's right (x < 0), bands from the chin up are lower
    face, middle face, lower lid, upper lid, upper face; a one-cell border is the rest of the head.
    """
    xs = np.linspace(-width / 2, width / 2, nx)
    ys = np.linspace(-height / 2, height / 2, ny)
    gx, gy = np.meshgrid(xs, ys)
    gz = bulge * (1.0 - (gx / width) ** 2 * 2 - (gy / height) ** 2 * 2)
    pts = np.stack([gx.ravel(), gy.ravel(), gz.ravel()], axis=1)
    grid_col, grid_row = np.meshgrid(np.arange(nx), np.arange(ny))
    col, row = grid_col.ravel(), grid_row.ravel()
    band = np.clip(((row - 1) * 5) // max(ny - 2, 1), 0, 4)
    region = np.where(pts[:, 0] < 0, 1 + band, 6 + band)
    border = (col == 0) | (col == nx - 1) | (row == 0) | (row == ny - 1)
    region = np.where(border, 11, region)
    quads = np.array([(r * nx + c, r * nx + c + 1, (r + 1) * nx + c + 1, (r + 1) * nx + c)
                      for r in range(ny - 1) for c in range(nx - 1)])
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    order = np.argsort(region, kind="stable")
    new_index = np.empty_like(order)
    new_index[order] = np.arange(len(order))
    region = region[order].astype(np.int8)
    subregions = {name: np.zeros(len(order), dtype=bool) for name in SUBREGIONS}
    subregions["lower_lip"] = np.isin(region, (1, 6)) & (pts[order, 1] > ys[1])
    return FaceMesh(vertices=pts[order].astype(np.float64), triangles=new_index[tris].astype(np.int32),
                    region=region, subregions=subregions, tint=plain_tint(len(order)),
                    landmarks={}, lod=lod)


def random_muscles(rng: np.random.Generator, mesh: FaceMesh, count: int, spread: float = 1.0,
                   flags: str = "reach", names: list[str] | None = None, under_skin: bool = False) -> MuscleSet:
    """``count`` random muscles over ``mesh``: attachments behind the surface, pulling along it.

    By default the attachments lie on a plane behind the patch (for ``synthetic_face``);
    ``under_skin=True`` puts each one 1.5 cm inside a random face vertex, pointing outwards (for a
    closed head). ``flags="reach"`` flags every region that has a vertex within rf + sum(k) of the
    attachment (a correct cut-off); ``"random"`` flags random regions (the solvers must still
    agree). ``names`` (default muscle_0, muscle_1, ...) lets a random set stand in for a real one.
    """
    centre = mesh.vertices.mean(axis=0)
    extent = mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)
    if under_skin:
        skin = mesh.vertices[rng.choice(np.flatnonzero(mesh.region != 11), count)]
        outward = (skin - centre) / np.linalg.norm(skin - centre, axis=1, keepdims=True)
        v1 = skin - 1.5 * outward
        v2 = v1 + 3.0 * outward + rng.normal(0, 1.5, (count, 3))
    else:
        v1 = centre + (rng.random((count, 3)) - 0.5) * extent * [0.8, 0.8, 0.0] * spread
        v1[:, 2] = mesh.vertices[:, 2].min() - 0.5
        v2 = v1 + np.column_stack([rng.normal(0, 2, count), rng.normal(0, 2, count), rng.uniform(1, 3, count)])
    omega = np.radians(rng.uniform(20, 80, count))
    rs = rng.uniform(1.0, 4.0, count)
    rf = rs + rng.uniform(1.0, 5.0, count)
    k = rng.uniform(0.2, 1.2, count)
    if flags == "reach":
        regions = np.zeros((count, len(REGIONS)), dtype=bool)
        for m in range(count):
            near = np.linalg.norm(mesh.vertices - v1[m], axis=1) <= rf[m] + k.sum()
            regions[m, np.unique(mesh.region[near]) - 1] = True
    else:
        regions = rng.random((count, len(REGIONS))) < 0.5
    labels = tuple(names) if names is not None else tuple(f"muscle_{m}" for m in range(count))
    return MuscleSet(names=labels, v1=v1, v2=v2, omega=omega,
                     rs=rs, rf=rf, k=k, regions=regions, au=tuple(("AU12",) for _ in range(count)),
                     doc=tuple("" for _ in range(count)), wrinkle_height=np.zeros(count),
                     wrinkle_count=np.zeros(count, dtype=np.int64), source="<random>")
