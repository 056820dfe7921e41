"""Measurements of a solved face in the terms FACS describes it (cm on the mesh).

FACS says what an action unit does to the face: the inner brow comes down and in (AU4), the
nostril wings rise (AU9), the upper lid uncovers the iris (AU5). A researcher who drives the face
with exact AU intensities, and the tests that keep the expressions from drifting, need those
changes as numbers on the solved mesh rather than as an impression of a picture. ``FaceFeatures``
finds the features once on the rest mesh (lid margins, brow heads, nostril wings, lip midline,
mouth corners, the glabella and the nose bridge), and ``measure`` reads them off a posed mesh.

Sides: the numbers are per side ("right", "left": the subject's) and the summary is the weaker
side, so a target "each brow moves 0.5 cm" holds for both. Distances along the lid margins are
read at the x of the eye centre (the iris' vertical midline for a forward gaze).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puppeteer.face.geometry import boundary_vertices
from puppeteer.face.mesh import REGION_NUMBER, FaceMesh

SIDES = ("right", "left")
SIGN = {"right": -1.0, "left": 1.0}


def near(vertices: np.ndarray, point, radius: float, front: float = 0.0) -> np.ndarray:
    """Indices of vertices within ``radius`` of ``point`` in (x, y), the front-most layer only.

    Several sheets of the head share an (x, y) (the face and the back of the head); only the
    vertices within ``front`` cm of the front-most one there are kept.
    """
    d = np.hypot(vertices[:, 0] - point[0], vertices[:, 1] - point[1])
    idx = np.flatnonzero(d <= radius)
    if len(idx) == 0:
        raise ValueError(f"no vertex within {radius} cm of {point}")
    z = vertices[idx, 2]
    return idx[z >= z.max() - max(front, 0.6)]


@dataclass(frozen=True)
class FaceFeatures:
    """Vertex sets of the features, found on the rest mesh of the default head's layout."""

    rest: np.ndarray
    normals: np.ndarray
    eye_centre: dict[str, np.ndarray]
    iris_radius: float
    upper_margin: dict[str, np.ndarray]
    lower_margin: dict[str, np.ndarray]
    brow_inner: dict[str, np.ndarray]
    brow_middle: dict[str, np.ndarray]
    brow_outer: dict[str, np.ndarray]
    ala: dict[str, np.ndarray]
    infraorbital: dict[str, np.ndarray]
    fold: dict[str, np.ndarray]
    fold_cheek: dict[str, np.ndarray]
    mouth_corner: dict[str, int]
    lip: dict[str, int]
    lip_midline: dict[str, np.ndarray]
    glabella: np.ndarray
    nose_root: np.ndarray
    nose_bridge: np.ndarray


def features(mesh: FaceMesh, normals: np.ndarray, iris_radius: float, ala=(1.25, -1.15),
             fold=((1.85, -1.0), (3.35, -5.4))) -> FaceFeatures:
    """The features of ``mesh`` (the default head's landmarks, regions and eyebrow band).

    ``ala`` is the nostril wing's (|x|, y) and ``fold`` the nasolabial line's ends (|x|, y), both
    from configs/face/head.toml.
    """
    v = mesh.vertices
    n = mesh.n_vertices
    edge = boundary_vertices(mesh.triangles, n)
    lm = mesh.landmarks
    brows = mesh.subregions["eyebrows"]
    out: dict[str, dict] = {k: {} for k in ("centre", "up", "lo", "bi", "bm", "bo", "ala", "io",
                                            "fold", "cheek", "corner")}
    for side in SIDES:
        s = SIGN[side]
        c = np.asarray(lm[f"eye_{side}_center"], float)
        out["centre"][side] = c
        out["up"][side] = np.flatnonzero(edge & (mesh.region == REGION_NUMBER[f"{side}_upper_eyelid"]))
        out["lo"][side] = np.flatnonzero(edge & (mesh.region == REGION_NUMBER[f"{side}_lower_eyelid"]))
        band = np.flatnonzero(brows & (np.sign(v[:, 0]) == s))
        ax = np.abs(v[band, 0])
        out["bi"][side] = band[ax <= ax.min() + 0.7]
        out["bo"][side] = band[ax >= ax.max() - 0.7]
        mid = 0.5 * (ax.min() + ax.max())
        out["bm"][side] = band[np.abs(ax - mid) <= 0.4]
        out["ala"][side] = near(v, (s * ala[0], ala[1]), 0.3)
        out["io"][side] = near(v, (c[0], c[1] - 1.5), 0.5)
        (x0, y0), (x1, y1) = fold
        y = y0 + 0.3 * (y1 - y0)
        x = x0 + 0.3 * (x1 - x0)
        out["fold"][side] = near(v, (s * x, y), 0.45)
        out["cheek"][side] = near(v, (s * (x + 0.9), y), 0.45)
        out["corner"][side] = int(np.linalg.norm(v - lm[f"mouth_corner_{side}"], axis=1).argmin())
    lip = {k: int(np.linalg.norm(v - lm[k], axis=1).argmin())
           for k in ("upper_lip_outer", "lower_lip_outer", "upper_lip_inner", "lower_lip_inner")}
    midline = {name: _midline_column(v, mesh.subregions[f"{name}_lip"]) for name in ("upper", "lower")}
    inner = float(np.abs(v[np.concatenate([out["bi"][s] for s in SIDES]), 0]).min())
    brow_y = float(v[np.concatenate([out["bi"][s] for s in SIDES]), 1].mean())
    return FaceFeatures(
        rest=np.array(v), normals=np.asarray(normals[:n]), eye_centre=out["centre"],
        iris_radius=float(iris_radius), upper_margin=out["up"], lower_margin=out["lo"],
        brow_inner=out["bi"], brow_middle=out["bm"], brow_outer=out["bo"], ala=out["ala"],
        infraorbital=out["io"], fold=out["fold"], fold_cheek=out["cheek"],
        mouth_corner=out["corner"], lip=lip, lip_midline=midline,
        glabella=_box(v, inner, brow_y - 0.9, brow_y + 0.3),
        nose_root=_box(v, 0.7, brow_y - 1.6, brow_y - 0.5),
        nose_bridge=_box(v, 0.6, brow_y - 2.2, brow_y - 1.1))


def _midline_column(v: np.ndarray, lip: np.ndarray) -> np.ndarray:
    """The vertices of a lip sub-region in its columns nearest the midline, both sides (the red
    from the seam to the vermilion border)."""
    idx = np.flatnonzero(lip)
    ax = np.abs(v[idx, 0])
    return idx[ax <= ax.min() + 0.1]


def _box(v: np.ndarray, half_width: float, y_lo: float, y_hi: float) -> np.ndarray:
    """Front-most vertices with |x| <= half_width and y_lo <= y <= y_hi (the midline's skin)."""
    idx = np.flatnonzero((np.abs(v[:, 0]) <= half_width) & (v[:, 1] >= y_lo) & (v[:, 1] <= y_hi))
    return idx[v[idx, 2] >= v[idx, 2].max() - 2.5]


def _margin_y(points: np.ndarray, x: float) -> float:
    """y of a lid margin (a polyline of vertices) at ``x``, linear between its vertices."""
    order = np.argsort(points[:, 0])
    return float(np.interp(x, points[order, 0], points[order, 1]))


def _sag(points: np.ndarray, x: float) -> float:
    """How far the margin at ``x`` lies below the chord between its two ends (cm; lower lid: > 0)."""
    order = np.argsort(points[:, 0])
    p = points[order]
    chord = np.interp(x, [p[0, 0], p[-1, 0]], [p[0, 1], p[-1, 1]])
    return float(chord - _margin_y(p, x))


def measure(f: FaceFeatures, posed: np.ndarray, smooth: np.ndarray | None = None) -> dict[str, float]:
    """The named measurements (cm) of ``posed`` (N, 3) against the rest face.

    ``smooth`` is the same pose solved without wrinkles: given, the wrinkles' relief (the
    height from the deepest crease to the highest fold, along the rest normals) is measured in
    the glabella, at the nose root and across the nose bridge. Per-side values are named
    ``<name>.<side>``; ``<name>`` alone is the weaker side (the smaller value).
    """
    p = np.asarray(posed)[: len(f.rest)]
    r = f.rest
    out: dict[str, float] = {}

    def sided(name: str, values: dict[str, float]) -> None:
        for side, value in values.items():
            out[f"{name}.{side}"] = float(value)
        out[name] = float(min(values.values()))

    ir = f.iris_radius
    c = f.eye_centre
    up = {s: _margin_y(p[f.upper_margin[s]], c[s][0]) for s in SIDES}
    lo = {s: _margin_y(p[f.lower_margin[s]], c[s][0]) for s in SIDES}
    lo_rest = {s: _margin_y(r[f.lower_margin[s]], c[s][0]) for s in SIDES}
    sided("upper_lid_cover", {s: c[s][1] + ir - up[s] for s in SIDES})
    sided("upper_lid_above_iris", {s: up[s] - (c[s][1] + ir) for s in SIDES})
    sided("lower_lid_above_iris", {s: lo[s] - (c[s][1] - ir) for s in SIDES})
    sided("lower_lid_raise", {s: lo[s] - lo_rest[s] for s in SIDES})
    sided("lower_lid_sag", {s: _sag(p[f.lower_margin[s]], c[s][0]) for s in SIDES})
    sided("lower_lid_straightened", {s: _sag(r[f.lower_margin[s]], c[s][0]) - out[f"lower_lid_sag.{s}"]
                                     for s in SIDES})
    d = p - r
    mean = {k: {s: d[getattr(f, k)[s]].mean(axis=0) for s in SIDES}
            for k in ("brow_inner", "brow_middle", "brow_outer", "ala", "infraorbital")}
    sided("brow_inner_lowered", {s: -mean["brow_inner"][s][1] for s in SIDES})
    sided("brow_inner_raised", {s: mean["brow_inner"][s][1] for s in SIDES})
    sided("brow_inner_medial", {s: -SIGN[s] * mean["brow_inner"][s][0] for s in SIDES})
    sided("brow_outer_raised", {s: mean["brow_outer"][s][1] for s in SIDES})
    inner = {s: p[f.brow_inner[s]].mean(axis=0) for s in SIDES}
    out["brow_gap"] = float(inner["left"][0] - inner["right"][0])
    arch = {}
    for s in SIDES:
        ends = 0.5 * (p[f.brow_inner[s], 1].mean() + p[f.brow_outer[s], 1].mean())
        arch[s] = p[f.brow_middle[s], 1].mean() - ends
    sided("brow_arch", arch)
    sided("ala_raised", {s: mean["ala"][s][1] for s in SIDES})
    sided("infraorbital_raised", {s: mean["infraorbital"][s][1] for s in SIDES})
    n = f.normals
    depth = {}
    for s in SIDES:
        fold = np.einsum("ij,ij->i", d[f.fold[s]], n[f.fold[s]]).mean()
        cheek = np.einsum("ij,ij->i", d[f.fold_cheek[s]], n[f.fold_cheek[s]]).mean()
        depth[s] = cheek - fold
    sided("nasolabial_deepened", depth)
    lip = f.lip
    out["upper_lip_raised"] = float(d[lip["upper_lip_outer"], 1])
    sided("mouth_corner_lateral", {s: SIGN[s] * d[f.mouth_corner[s], 0] for s in SIDES})
    sided("mouth_corner_raised", {s: d[f.mouth_corner[s], 1] for s in SIDES})
    out["mouth_width"] = float(p[f.mouth_corner["left"], 0] - p[f.mouth_corner["right"], 0])

    # the lips at the midline: each lip's red from the seam (its vertex nearest the other lip)
    # to the vermilion border, the opening between the seams and the mouth's whole height
    edges = {}
    for q, when in ((r, "rest"), (p, "posed")):
        for name in ("upper", "lower"):
            y = q[f.lip_midline[name], 1]
            edges[when, name] = (float(y.max()), float(y.min()))
    for name in ("upper", "lower"):
        height = {when: edges[when, name][0] - edges[when, name][1] for when in ("rest", "posed")}
        out[f"{name}_lip_red_height"] = height["posed"]
        out[f"{name}_lip_thinning"] = 1.0 - height["posed"] / height["rest"]
    rest_red = sum(edges["rest", n][0] - edges["rest", n][1] for n in ("upper", "lower"))
    out["lip_red_height"] = out["upper_lip_red_height"] + out["lower_lip_red_height"]
    out["lip_thinning"] = 1.0 - out["lip_red_height"] / rest_red
    out["mouth_opening"] = edges["posed", "upper"][1] - edges["posed", "lower"][0]
    out["mouth_height"] = edges["posed", "upper"][0] - edges["posed", "lower"][1]
    both = np.concatenate([f.lip_midline["upper"], f.lip_midline["lower"]])
    out["lips_pressed"] = float(-d[both, 2].mean())
    if smooth is not None:
        w = np.einsum("ij,ij->i", p - np.asarray(smooth)[: len(r)], n)
        for name in ("glabella", "nose_root", "nose_bridge"):
            idx = getattr(f, name)
            out[f"{name}_relief"] = float(w[idx].max() - w[idx].min())
    return out
