"""Teeth and gums of the default mouth: shapes along a dental arch, as plain triangle meshes.

Each dental arch (upper, lower) is a curve in the occlusal plane: a circular front through the
incisors and canines, then nearly straight sides going back, a little apart (the molars sit
wider than the canines). Teeth are placed along it by their widths (average adult crowns, in
cm, scaled with the mouth's width), each a superellipsoid shaped by its kind:

- incisors: thin blades whose thickness tapers to a flat cutting edge, a little rounded at the
  corners;
- canines: thicker, their edge rising to a point;
- premolars and molars: boxy crowns, wider towards the chewing surface, with a shallow
  groove across it that leaves the cusps standing.

A crown's long axis points from its root (the gum line) to its edge: down for the upper teeth,
up for the lower. The gums are a rounded band along each arch over the teeth's necks. Vertices
carry a "shade" in 0..1 (0 at the neck, 1 at the edge) for the shader's ivory gradient and edge
translucency. Everything is built once, at rest; the lower arch follows the jaw as one rigid body.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# kind, width (mesio-distal), crown height, thickness (labio-lingual), cm, from the midline back
UPPER = (("incisor", 0.86, 1.05, 0.70), ("incisor", 0.66, 0.92, 0.62), ("canine", 0.76, 1.0, 0.80),
         ("premolar", 0.70, 0.82, 0.90), ("premolar", 0.66, 0.78, 0.90), ("molar", 1.0, 0.72, 1.08),
         ("molar", 0.90, 0.68, 1.02))
LOWER = (("incisor", 0.53, 0.90, 0.58), ("incisor", 0.59, 0.93, 0.60), ("canine", 0.68, 1.02, 0.76),
         ("premolar", 0.70, 0.80, 0.80), ("premolar", 0.71, 0.78, 0.84), ("molar", 1.10, 0.74, 1.04),
         ("molar", 1.05, 0.70, 1.00))
FRONT_RADIUS = 1.9          # cm: the arch's circular front, through incisors and canines
FRONT_ANGLE = np.radians(78.0)
SIDE_SPREAD = np.radians(8.0)   # the sides' angle away from straight back
GAP = 0.015                 # cm between neighbouring crowns


@dataclass(frozen=True)
class Mesh:
    """Triangles with positions (V, 3), normals (V, 3), a shade (V,) and indices (T, 3)."""

    positions: np.ndarray
    normals: np.ndarray
    shade: np.ndarray
    triangles: np.ndarray

    @staticmethod
    def join(parts: list["Mesh"]) -> "Mesh":
        offsets = np.cumsum([0] + [len(p.positions) for p in parts])
        return Mesh(np.vstack([p.positions for p in parts]), np.vstack([p.normals for p in parts]),
                    np.concatenate([p.shade for p in parts]),
                    np.vstack([p.triangles + o for p, o in zip(parts, offsets)]).astype(np.int32))


def arch_point(length: np.ndarray, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points of the arch at signed arc lengths from its front (positive towards +x).

    Returns (L, 2) x, z (z from the front, negative backwards), (L, 2) unit directions along
    the arch away from the midline, and (L, 2) unit outward (labial, buccal) normals.
    """
    length = np.asarray(length, dtype=np.float64)
    s = np.abs(length) / scale
    sign = np.where(length < 0, -1.0, 1.0)
    r, a = FRONT_RADIUS, FRONT_ANGLE
    ang = np.minimum(s / r, a)
    x, z = r * np.sin(ang), -r * (1.0 - np.cos(ang))
    tx, tz = np.cos(ang), -np.sin(ang)
    rest = np.maximum(s - r * a, 0.0)
    # past the front the direction turns from the circle's end tangent to the sides' over 1 cm;
    # integrating the linear turn keeps the curve smooth
    side_x, side_z = np.sin(SIDE_SPREAD), -np.cos(SIDE_SPREAD)
    k = np.clip(rest, 0.0, 1.0)
    dx, dz = (1 - k) * tx + k * side_x, (1 - k) * tz + k * side_z
    turn = np.minimum(rest, 1.0)
    x = x + turn * tx + 0.5 * turn * turn * (side_x - tx) + np.maximum(rest - 1.0, 0.0) * side_x
    z = z + turn * tz + 0.5 * turn * turn * (side_z - tz) + np.maximum(rest - 1.0, 0.0) * side_z
    n = np.hypot(dx, dz)
    dx, dz = dx / n, dz / n
    point = np.stack([sign * x, z], -1) * scale
    along = np.stack([sign * dx, dz], -1)
    outward = np.stack([-sign * dz, dx], -1)
    return point, along, outward


def _unit_sphere(rings: int, segments: int) -> tuple[np.ndarray, np.ndarray]:
    """Points of a UV sphere with poles on +-y (root at -1, edge at +1) and its triangles."""
    theta = np.linspace(0.0, np.pi, rings + 1)
    phi = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    t, f = np.meshgrid(theta, phi, indexing="ij")
    pts = np.stack([np.sin(t) * np.cos(f), -np.cos(t), np.sin(t) * np.sin(f)], -1).reshape(-1, 3)
    idx = np.arange((rings + 1) * segments).reshape(rings + 1, segments)
    a, b = idx[:-1], np.roll(idx[:-1], -1, axis=1)
    c, d = idx[1:], np.roll(idx[1:], -1, axis=1)
    tris = np.concatenate([np.stack([a, c, b], -1).reshape(-1, 3), np.stack([b, c, d], -1).reshape(-1, 3)])
    return pts, tris


def _signed_power(v: np.ndarray, p: float) -> np.ndarray:
    return np.sign(v) * np.abs(v) ** p


def crown(kind: str, width: float, height: float, thickness: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A crown in its own frame: x across (mesio-distal), y from the neck (0) to the edge
    (``height``), z out of the mouth (labial). Returns positions, triangles and the shade."""
    pts, tris = _unit_sphere(6, 8)
    x, y, z = pts[:, 0], pts[:, 1], pts[:, 2]
    t = 0.5 * (y + 1.0)                          # 0 at the neck, 1 at the edge
    if kind == "incisor":
        ex, ey, ez = 0.45, 0.35, 0.6
        thick = 1.0 - 0.82 * t ** 1.6           # tapers to the cutting edge
        wide = 0.86 + 0.14 * np.sin(np.pi * np.clip(t * 1.2, 0, 1))
    elif kind == "canine":
        ex, ey, ez = 0.6, 0.45, 0.6
        thick = 1.0 - 0.6 * t ** 1.5
        wide = 0.9 + 0.1 * np.sin(np.pi * t)
    else:
        ex, ey, ez = 0.35, 0.3, 0.35
        thick = 0.88 + 0.12 * t
        wide = 0.84 + 0.16 * t
    px = 0.5 * width * _signed_power(x, ex) * wide
    py = height * (0.5 + 0.5 * _signed_power(y, ey))
    pz = 0.5 * thickness * _signed_power(z, ez) * thick
    u = 2.0 * px / width                         # -1..1 across the crown
    if kind == "canine":
        py = py + 0.12 * height * (1.0 - np.abs(u)) ** 2 * t ** 3 - 0.06 * height * t ** 3
    elif kind in ("premolar", "molar"):
        groove = np.exp(-(2.0 * pz / thickness) ** 2 / 0.08) * t ** 4
        py = py - 0.1 * height * groove
    elif kind == "incisor":
        py = py - 0.04 * height * np.abs(u) ** 3 * t ** 4   # corners a little rounded
    return np.stack([px, py, pz], -1), tris, t


def vertex_normals(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(V, 3) unit area-weighted vertex normals."""
    a, b, c = (positions[triangles[:, i]] for i in range(3))
    face = np.cross(b - a, c - a)
    out = np.zeros_like(positions)
    for i in range(3):
        np.add.at(out, triangles[:, i], face)
    return out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-12)


@dataclass(frozen=True)
class ArchPlacement:
    """Where an arch sits in the head: its front at (0, occlusal_y, front_z), crowns growing
    from their necks towards the occlusal plane (``upward`` for the lower arch)."""

    occlusal_y: float
    front_z: float
    upward: bool
    scale: float


def _frame3(v2: np.ndarray) -> np.ndarray:
    """An (x, z) direction as a 3D vector."""
    return np.array([v2[0], 0.0, v2[1]])


def arch_teeth(table, place: ArchPlacement) -> Mesh:
    """Every crown of one arch (both sides), placed along the arch with its labial face out."""
    parts = []
    up = np.array([0.0, 1.0 if place.upward else -1.0, 0.0])
    for side in (-1.0, 1.0):
        start = 0.0
        for kind, width, height, thickness in table:
            w, h, t = width * place.scale, height * place.scale, thickness * place.scale
            point, along, outward = (a[0] for a in arch_point(np.array([side * (start + 0.5 * w)]), place.scale))
            start += w + GAP * place.scale
            local, tris, shade = crown(kind, w - GAP * place.scale, h, t)
            across, out = _frame3(along), _frame3(outward)
            # the arch runs along the crowns' labial faces: the centre is half a thickness inside
            centre = np.array([point[0], place.occlusal_y, place.front_z + point[1]]) - 0.5 * t * out
            neck = centre - up * h
            pos = neck + local[:, :1] * across + local[:, 1:2] * up + local[:, 2:3] * out
            if np.dot(np.cross(across, up), out) < 0:    # keep the triangles facing outwards
                tris = tris[:, ::-1]
            parts.append(Mesh(pos, vertex_normals(pos, tris), shade, tris))
    return Mesh.join(parts)


def _necks(table, scale: float, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Crown height and thickness along the arch at arc lengths |s| (interpolated)."""
    widths = np.array([w for _, w, _, _ in table]) * scale
    centres = np.cumsum(np.r_[0.0, widths[:-1] + GAP * scale]) + 0.5 * widths
    heights = np.array([h for _, _, h, _ in table]) * scale
    thick = np.array([t for _, _, _, t in table]) * scale
    return np.interp(np.abs(s), centres, heights), np.interp(np.abs(s), centres, thick)


def gum_band(table, place: ArchPlacement, depth: float, samples: int = 24) -> Mesh:
    """A rounded band along the arch over the crowns' necks: a tube of elliptic section the
    teeth grow out of, reaching ``depth`` past the necks (away from the occlusal plane)."""
    scale = place.scale
    length = sum(w + GAP for _, w, _, _ in table) * scale
    s = np.linspace(-length, length, samples)
    pts, _, outward = arch_point(s, scale)
    height, thick = _necks(table, scale, s)
    ring = np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)
    up = np.array([0.0, 1.0 if place.upward else -1.0, 0.0])
    rows = []
    for (px, pz), o, h, t in zip(pts, outward, height, thick):
        out = _frame3(o)
        centre = np.array([px, place.occlusal_y, place.front_z + pz]) - 0.5 * t * out \
            - up * (h + 0.3 * depth)
        r_out, r_up = 0.5 * t + 0.1 * scale, 0.5 * depth + 0.12 * scale
        rows.append(centre + np.cos(ring)[:, None] * r_out * out + np.sin(ring)[:, None] * r_up * up)
    grid = np.array(rows)                                      # (samples, ring, 3)
    n_s, n_r = grid.shape[:2]
    idx = np.arange(n_s * n_r).reshape(n_s, n_r)
    a, b = idx[:-1], np.roll(idx[:-1], -1, axis=1)
    c, d = idx[1:], np.roll(idx[1:], -1, axis=1)
    tris = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([b, d, c], -1).reshape(-1, 3)])
    pos = grid.reshape(-1, 3)
    normals = vertex_normals(pos, tris)
    centre = np.repeat(grid.mean(axis=1), n_r, axis=0)
    if np.mean(np.einsum("ij,ij->i", normals, pos - centre)) < 0:
        tris, normals = tris[:, ::-1], -normals
    return Mesh(pos, normals, np.zeros(len(pos)), tris.astype(np.int32))
