"""Build the default head mesh: loops, samples, triangulation, openings, regions, ordering.

Steps: (1) edge loops around the eyes and mouth in the front plane, lifted onto the face;
(2) Poisson-disc samples elsewhere, on the right half, mirrored; (3) the convex hull of the
points' ray directions from the head centre is a triangulation of the sphere, hence of the
star-shaped head; (4) the triangles inside the lid margins and the lip-seam lens are removed,
which leaves the eye openings and a real lip seam; (5) the lens is closed to a small parting in
3D; (6) every vertex gets one of the eleven regions and the sub-region masks; (7) vertices are
reordered by region. Levels of detail subdivide every triangle into four and cast the new
vertices onto the same surface, so larger meshes show the same face.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.spatial import ConvexHull, cKDTree

from puppeteer.face.head import ears as E
from puppeteer.face.head import loops as L
from puppeteer.face.head import rows as R
from puppeteer.face.head.flips import delaunay_flips, unfold
from puppeteer.face.head.regions import assign_regions, brow_tint, lash_tint, lip_tint
from puppeteer.face.head.sampling import fibonacci_sphere, poisson_half, spacing
from puppeteer.face.head.shape import HeadShape
from puppeteer.face.mesh import FaceMesh
from puppeteer.face.outline import OutlineRefinement

MIRROR = np.array([-1.0, 1.0, 1.0])


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _on_face(shape: HeadShape, xy: np.ndarray) -> np.ndarray:
    """Points of the face height field above (x, y) positions.

    Loop vertices (lids, lips) are placed this way rather than by casting their ray: around the
    lip seam a ray from the centre can graze the lower lip and leave the head twice, while the
    height field has exactly one point above each (x, y).
    """
    return np.column_stack([xy, shape.face_height(xy[:, 0], xy[:, 1])])


def _lift(shape: HeadShape, xy: np.ndarray) -> np.ndarray:
    """Ray directions through the face points above the (x, y) positions."""
    return _unit(_on_face(shape, xy) - shape.centre)


def _wind_outwards(dirs: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Triangles turned counter-clockwise seen from outside (the rays point outwards)."""
    tri = np.array(tri, dtype=np.int64)
    a, b, c = dirs[tri[:, 0]], dirs[tri[:, 1]], dirs[tri[:, 2]]
    flip = (np.cross(b - a, c - a) * (a + b + c)).sum(1) < 0
    tri[flip] = tri[flip][:, ::-1]
    return tri


def _wind_as_one(dirs: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """A consistently oriented patch turned outwards as a whole.

    The mouth's grid and strip come consistently oriented from their construction (every inner
    edge runs once each way), so only the patch's sense is in question; it is taken from the
    sum of the triangles' signed areas in ray space. Judging each triangle on its own, as
    ``_wind_outwards`` does, fails on the thin ones: where three rays are nearly in line the
    sign of their triple product says nothing, and such a triangle came out wound against its
    neighbours.
    """
    tri = np.array(tri, dtype=np.int64)
    a, b, c = dirs[tri[:, 0]], dirs[tri[:, 1]], dirs[tri[:, 2]]
    return tri if (np.cross(b - a, c - a) * (a + b + c)).sum() > 0 else tri[:, ::-1].copy()


def _stitch(dirs, xy, tri, in_loops, grid, outer_ring, by_angle=False) -> np.ndarray:
    """The hull's triangles away from a family of loops, the loops' own grid, and a strip between.

    Every hull triangle touching a vertex of the loops (``in_loops``) is dropped; the grid
    covers the rings, and the strip between the grid's outermost ring and the hull's remaining
    edge is zipped. Used for the mouth and for each eye; round an eye the strip is zipped by
    angle about the eye (``loops.zip_by_angle``), which the greedy rule of ``loops.zip_loops``
    did not keep in step with the eye's rings once the samples fell differently.
    """
    away = tri[~in_loops[tri].any(axis=1)]
    on_edge = np.zeros(len(dirs), bool)
    on_edge[tri[in_loops[tri].any(axis=1)].ravel()] = True
    on_edge &= ~in_loops
    rim = L.ordered_boundary(away, on_edge)
    # run both loops the same way round the mouth: by the sign of their areas in the front plane
    def area(loop):
        p = xy[loop]
        return 0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
    centre = xy[outer_ring].mean(axis=0)
    ring = outer_ring[np.argsort(np.arctan2(xy[outer_ring, 1] - centre[1],
                                            xy[outer_ring, 0] - centre[0]), kind="stable")]
    if np.sign(area(rim)) != np.sign(area(ring)):
        rim = rim[::-1]
    strip = L.zip_by_angle(ring, rim, xy) if by_angle else L.zip_loops(ring, rim, xy)
    return np.vstack([away, _wind_as_one(dirs, grid), _wind_as_one(dirs, strip)])


def _eye_grid(dirs, xy, members, ring) -> np.ndarray:
    """Triangles between consecutive eye rings, each strip zipped in the front plane.

    The rings run in order round the eye (``loops.eye_loops``), so zipping ring k to ring k + 1
    joins only neighbouring rings. The convex hull of the rays did not: above the inner canthus
    the lid climbs steeply to the brow, the rays there meet the surface at a grazing angle and
    neighbouring rings land close together (even out of order) in ray space, and the hull joined
    rings two apart with triangles that stood across the slope; their edges are loop edges,
    which the Delaunay flips keep, so nothing repaired them. In the front plane the face is a
    height field and the rings are nested, so the strips between them cannot fold.
    """
    strips = []
    for k in range(int(ring.max())):
        strip = L.zip_loops(members[ring == k], members[ring == k + 1], xy)
        strips.append(_wind_as_one(dirs, strip))
    return np.vstack(strips)


def _stitch_eyes(dirs, xy, tri, labels, n_free, n_eye, n_half) -> np.ndarray:
    """Both eyes' grids and strips: the right eye's built, the left eye's its mirror image.

    The vertices are mirror images (index k on the right, k + n_half on the left) and so is the
    hull round the eyes, but stitching each eye on its own is not mirror-symmetric (a strip is
    walked the same way round both eyes, which mirrored is the other way), and the left eye came
    out with folds the right one did not have. Mirrored, the two eyes are triangulated alike.
    """
    right = np.arange(n_free, n_free + n_eye)
    in_right = np.zeros(len(dirs), bool)
    in_right[right] = True
    grid = _eye_grid(dirs, xy, right, labels["ring"][right])
    outer = right[labels["ring"][right] == labels["ring"][right].max()]
    tri = _stitch(dirs, xy, tri, in_right, grid, outer, by_angle=True)
    added = tri[in_right[tri].any(axis=1)]
    mirror = np.r_[np.arange(n_half) + n_half, np.arange(n_half)]
    in_left = np.zeros(len(dirs), bool)
    in_left[right + n_half] = True
    return np.vstack([tri[~in_left[tri].any(axis=1)], mirror[added][:, ::-1]])


def _facing(verts: np.ndarray, tri: np.ndarray, centre: np.ndarray) -> np.ndarray:
    a, b, c = verts[tri[:, 0]], verts[tri[:, 1]], verts[tri[:, 2]]
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), (a + b + c) / 3 - centre)


def _relax_folds(shape: HeadShape, verts: np.ndarray, dirs: np.ndarray, tri: np.ndarray,
                 movable: np.ndarray, passes: int = 3) -> None:
    """Move a sample of a folded triangle to the middle of its neighbours (in place).

    What ``flips.unfold`` leaves: a sample with three triangles round it that lies outside the
    triangle of its neighbours (seen from the centre), so one of the three faces inwards and no
    flip can mend it. Its ray is turned to the mean of its neighbours' rays and cast again; the
    move is kept when every triangle round it then faces outwards. The sample's mirror image
    (the vertices are mirrored halves, k and k + n/2) moves with it, to the mirrored place, so
    the mesh stays symmetric even where only one side had folded.
    """
    half = len(verts) // 2
    for _ in range(passes):
        bad = np.flatnonzero(_facing(verts, tri, shape.centre) <= 0)
        if len(bad) == 0:
            return
        for v in np.unique(tri[bad].ravel()):
            if not movable[v]:
                continue
            m = v + half if v < half else v - half
            around = np.flatnonzero((tri == v).any(axis=1) | (tri == m).any(axis=1))
            ring = np.setdiff1d(np.unique(tri[(tri == v).any(axis=1)].ravel()), [v])
            d = _unit(dirs[ring].mean(axis=0))
            old = verts[[v, m]].copy(), dirs[[v, m]].copy()
            p = shape.cast(d[None])[0]
            verts[v], dirs[v] = p, d
            verts[m], dirs[m] = p * MIRROR, d * MIRROR
            if np.any(_facing(verts, tri[around], shape.centre) <= 0):
                verts[[v, m]], dirs[[v, m]] = old


def _triangulate(dirs: np.ndarray) -> np.ndarray:
    return _wind_outwards(dirs, ConvexHull(dirs).simplices)


def _remove_holes(tri, xy, hole_masks_polys):
    """Drop triangles with all corners on an opening's boundary and their centroid inside it."""
    keep = np.ones(len(tri), bool)
    for mask, poly in hole_masks_polys:
        on = mask[tri].all(axis=1)
        cen = xy[tri].mean(axis=1)
        keep &= ~(on & L.inside(cen, poly))
    return tri[keep]


def _ear_band(points: np.ndarray, e: dict, margin: np.ndarray) -> np.ndarray:
    """Candidates on the band of the ear rings (ears.ear_rings), which the rings' points own."""
    _, u, v = E.ear_coordinates(points, e)
    sd = E.outline(u, v, e)
    depths = e["rings"]["depths"]
    return (np.abs(points[:, 0]) > e["centre"][0] - 1.5) & (sd > -max(depths) - margin) & (sd < -min(depths) + margin)


def _candidates(shape: HeadShape, params: dict, oversample: float = 5.0):
    coarse = fibonacci_sphere(8000)
    coarse = coarse[coarse[:, 0] < 0.06]
    pts = shape.cast(coarse)
    tree = cKDTree(coarse)
    dist, nb = tree.query(coarse, k=7)
    ang = dist[:, 1:].mean(axis=1)
    surf = np.linalg.norm(pts[nb[:, 1:]] - pts[:, None, :], axis=2).mean(axis=1)
    stretch = surf / ang                              # cm of surface per radian of ray
    want = spacing(pts, params) / stretch             # wanted angular spacing
    count = np.ceil(oversample * (ang / want) ** 2).astype(int)
    rng = np.random.default_rng(2003)
    owner = np.repeat(np.arange(len(coarse)), count)
    jitter = rng.normal(size=(len(owner), 3)) * (0.6 * ang[owner])[:, None]
    dirs = _unit(coarse[owner] + jitter)
    dirs = dirs[dirs[:, 0] < 0]
    return dirs, shape.cast(dirs)


# Seeds of the Poisson-disc order tried in turn (see build_base).
SEEDS = tuple(20030101 + 7919 * k for k in range(8))


def build_base(params: dict) -> dict:
    """Vertices (rest positions), triangles and per-vertex labels at level of detail 0.

    The head is star-shaped, so every triangle faces away from its centre; where the samples
    fall badly beside a loop (the stitched strips, see _stitch) a fold can remain that neither
    the flips nor the relaxation mend, and which samples do so changes with every change to
    the proportions or the densities. The samples are then drawn again in another order (the
    next of ``SEEDS``): the first clean triangulation is the head, the same one every time.
    Only when no order gives one are folds relaxed by moving a sample (_relax_folds): a moved
    sample once sat where the imported-mesh path (anymesh) deformed it 0.2 mm differently.
    """
    prepared = _prepare(params)        # what does not depend on the sample order: made once
    for relax in (False, True):         # a moved sample is the last resort (see _relax_folds)
        for seed in SEEDS:
            base = _build_base(params, prepared, seed, relax)
            if np.all(_facing(base["vertices"], base["triangles"], base["shape"].centre) > 0):
                return base
    raise RuntimeError(f"every sample order ({len(SEEDS)} tried) leaves a folded triangle; "
                       "change the densities in configs/face/head.toml")


def _prepare(params: dict) -> dict:
    """The loops and the cast candidates, which every attempt of build_base shares.

    Casting the candidates is most of a build's time, and neither they nor the loops depend on
    the sample order, so a second attempt reuses them instead of casting them again (nothing
    here is modified by an attempt).
    """
    shape = HeadShape(params)
    eye = shape.eyes[0]
    el = L.eye_loops(eye, params["eye_loops"]["offsets"], params["eye_loops"]["counts"])
    ml = L.mouth_loops(shape.mouth, {**params["mouth"], **params["mouth_loops"]})
    half_mouth = ml.xy[:, 0] < 0

    # candidates on the right half: a coarse cast tells how far apart neighbouring rays land on
    # the surface (the stretch), then rays are drawn densely enough everywhere for the wanted
    # spacing, and cast exactly
    cand, cand_pts = _candidates(shape, params)
    cxy = cand_pts[:, :2]
    spc = spacing(cand_pts, params)
    front = cand_pts[:, 2] > 0
    margin_e = 0.45 * spc
    keep_out = front & (L.inside(cxy, el.outer) | (L.polygon_distance(cxy, el.outer) < margin_e))
    keep_out |= front & (L.inside(cxy, ml.outer) | (L.polygon_distance(cxy, ml.outer) < margin_e))
    row_margin = margin_e + 0.5 * params["forehead_rows"]["spacing"]
    keep_out |= front & R.row_band(cxy, params, shape.brow_y, row_margin)
    keep_out |= _ear_band(cand_pts, params["ears"], 0.5 * spc)
    return {"shape": shape, "el": el, "ml": ml, "half_mouth": half_mouth, "cand": cand,
            "cand_pts": cand_pts, "spc": spc, "keep_out": keep_out}


def _build_base(params: dict, prepared: dict, seed: int, relax: bool) -> dict:
    """One attempt of build_base with the Poisson-disc order ``seed``, folds relaxed or not."""
    shape, el, ml, half_mouth = prepared["shape"], prepared["el"], prepared["ml"], prepared["half_mouth"]
    cand = prepared["cand"]
    chosen = poisson_half(prepared["cand_pts"], cand, prepared["spc"], prepared["keep_out"], seed)

    # right half: free samples and forehead rows + right eye loops + right half of the mouth loops
    free_dirs = np.vstack([cand[chosen], _lift(shape, R.row_points(params, shape.brow_y)),
                           _unit(E.ear_rings(params["ears"]) - shape.centre)])
    eye_dirs = _lift(shape, el.xy)
    mouth_dirs = _lift(shape, ml.xy[half_mouth])
    right = np.vstack([free_dirs, eye_dirs, mouth_dirs])
    right = np.vstack([right])
    n_free, n_eye, n_mouth = len(free_dirs), len(eye_dirs), len(mouth_dirs)
    dirs = np.vstack([right, right * MIRROR])
    n_half = len(right)

    labels = {}
    kind = np.r_[np.zeros(n_free, int), np.ones(n_eye, int), np.full(n_mouth, 2)]
    ring = np.r_[np.full(n_free, -1), el.ring, ml.ring[half_mouth]]
    upper = np.r_[np.zeros(n_free, bool), el.upper, ml.upper[half_mouth]]
    labels["kind"] = np.r_[kind, kind]            # 0 free, 1 eye loop, 2 mouth loop
    labels["ring"] = np.r_[ring, ring]
    labels["upper"] = np.r_[upper, upper]

    on_loop = labels["kind"] > 0
    verts = np.empty_like(dirs)
    verts[~on_loop] = shape.cast(dirs[~on_loop])
    loop_pts = _on_face(shape, np.vstack([el.xy, ml.xy[half_mouth]]))
    verts[on_loop] = np.vstack([loop_pts, loop_pts * MIRROR])
    tri = _triangulate(dirs)
    xy = verts[:, :2]
    # the mouth rings as a regular grid, so the lens opens all the way to the corners
    mouth = np.flatnonzero(labels["kind"] == 2)
    in_mouth = np.zeros(len(dirs), bool)
    in_mouth[mouth] = True
    grid = L.ring_grid_triangles(xy, labels["ring"], labels["upper"], mouth)
    outer_ring = mouth[labels["ring"][mouth] == labels["ring"][mouth].max()]
    tri = _stitch(dirs, xy, tri, in_mouth, grid, outer_ring)
    # the right eye's rings zipped ring to ring in the front plane (see _eye_grid) and stitched
    # to the samples round them; the left eye gets the mirror image of those triangles
    tri = _stitch_eyes(dirs, xy, tri, labels, n_free, n_eye, n_half)
    # openings, judged in the front plane on the rest positions (mirror the polygons)
    is_eye0 = (labels["kind"] == 1) & (labels["ring"] == 0)
    is_lens = (labels["kind"] == 2) & (labels["ring"] == 0)
    side = np.r_[np.full(n_half, -1), np.full(n_half, 1)]
    hole_r = el.hole
    hole_l = el.hole * np.array([-1.0, 1.0])
    # use the lifted loop positions' xy (the cast keeps them where they were authored)
    tri = _remove_holes(tri, xy, [(is_eye0 & (side < 0), hole_r), (is_eye0 & (side > 0), hole_l),
                                  (is_lens, ml.hole)])
    tri = delaunay_flips(verts, tri, keep=labels["kind"] > 0)
    tri = unfold(verts, tri, shape.centre, keep=labels["kind"] > 0)
    if relax:
        _relax_folds(shape, verts, dirs, tri, labels["kind"] == 0)
    return {"shape": shape, "vertices": verts, "dirs": dirs, "triangles": tri, "labels": labels,
            "eye_holes": (hole_r, hole_l), "lens": ml.hole}


def subdivide(dirs: np.ndarray, tri: np.ndarray, labels: dict):
    """Split every triangle into four; new vertices at the normalised edge midpoints."""
    e = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    edges, inv = np.unique(e, axis=0, return_inverse=True)
    inv = inv.reshape(3, -1).T
    n = len(dirs)
    mid = _unit(dirs[edges[:, 0]] + dirs[edges[:, 1]])
    m01, m12, m20 = n + inv[:, 0], n + inv[:, 1], n + inv[:, 2]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    new_tri = np.vstack([np.stack([a, m01, m20], 1), np.stack([m01, b, m12], 1),
                         np.stack([m20, m12, c], 1), np.stack([m01, m12, m20], 1)])
    new_labels = {}
    ea, eb = edges[:, 0], edges[:, 1]
    same_kind = labels["kind"][ea] == labels["kind"][eb]
    same_ring = same_kind & (labels["ring"][ea] == labels["ring"][eb])
    new_labels["kind"] = np.r_[labels["kind"], np.where(same_ring, labels["kind"][ea], 0)]
    new_labels["ring"] = np.r_[labels["ring"], np.where(same_ring, labels["ring"][ea], -1)]
    new_labels["upper"] = np.r_[labels["upper"], labels["upper"][ea] & labels["upper"][eb]]
    # a new vertex between two loop vertices stays on the face height field (see _on_face)
    both_loop = (labels["kind"][ea] > 0) & (labels["kind"][eb] > 0)
    new_labels["feature"] = np.r_[labels.get("feature", labels["kind"] > 0), both_loop]
    return np.vstack([dirs, mid]), new_tri, new_labels, edges


def close_seam(shape: HeadShape, verts: np.ndarray, params: dict) -> np.ndarray:
    """Bring the lens's upper and lower branches together, leaving the rest parting.

    A monotone shift of y near the seam: points on the lens boundary land at the seam +- half the
    parting, points beyond keep their distance from the boundary, the shift fades out over
    ``band``. Monotone, so no triangle folds.
    """
    m, ml = params["mouth"], params["mouth_loops"]
    x, y = verts[:, 0], verts[:, 1]
    w = m["half_width"]
    s = np.clip(x / w, -1, 1)
    g = ml["lens_gap"] * np.sqrt(np.clip(1 - s ** 2, 0, 1))
    part = m["parting"] * np.sqrt(np.clip(1 - s ** 2, 0, 1))
    ys = shape.mouth.seam_y(x)
    sign = np.where(y >= ys, 1.0, -1.0)
    v = np.maximum(np.abs(y - ys) - g / 2, 0)
    band = 0.6
    near = (np.abs(x) < w + 1.0) & (verts[:, 2] > 0)
    shift = (g / 2 - part / 2) * np.clip(1 - v / band, 0, 1) ** 2
    out = verts.copy()
    out[:, 1] = np.where(near, y - sign * shift, y)
    return out


def build(params: dict, lod: int = 0) -> FaceMesh:
    base = build_base(params)
    shape, dirs, tri, labels = base["shape"], base["dirs"], base["triangles"], base["labels"]
    verts = base["vertices"]
    for _ in range(lod):
        n_old = len(dirs)
        dirs, tri, labels, edges = subdivide(dirs, tri, labels)
        feature = labels["feature"][n_old:]
        mid_xy = 0.5 * (verts[edges[:, 0], :2] + verts[edges[:, 1], :2])
        new = np.empty((len(edges), 3))
        new[feature] = _on_face(shape, mid_xy[feature])
        new[~feature] = shape.cast(dirs[n_old:][~feature])
        verts = np.vstack([verts, new])
    param_xy = verts[:, :2].copy()
    verts = close_seam(shape, verts, params)
    region, sub = assign_regions(shape, param_xy, verts, labels, params)
    brow = brow_tint(shape, param_xy, verts, params)
    lash = lash_tint(shape, param_xy, labels, params)
    hair = np.where((np.linalg.norm(lash, axis=1) < np.linalg.norm(brow, axis=1))[:, None], lash, brow)
    tint = np.column_stack([lip_tint(shape, param_xy, verts, labels, params), hair]).astype(np.float32)
    order = np.lexsort((verts[:, 0], -verts[:, 1], region))
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    mesh = FaceMesh(
        vertices=verts[order],
        triangles=rank[tri].astype(np.int32),
        region=region[order].astype(np.int8),
        subregions={k: v[order] for k, v in sub.items()},
        tint=tint[order],
        landmarks=landmarks(shape, params),
        lod=lod,
    )
    # drawn with a smooth outline: the coarse regions' long edges split on curves (face/outline.py)
    return replace(mesh, outline=OutlineRefinement.plan(mesh.vertices, mesh.triangles).arrays())


def landmarks(shape: HeadShape, params: dict) -> dict[str, np.ndarray]:
    """Named points of the default head (the same names as the landmark files of imported meshes)."""
    def on_face(x, y):
        return np.array([x, y, float(shape.face_height(np.array([x]), np.array([y]))[0])])
    m = params["mouth"]
    e = params["eyes"]
    out = {}
    for eye, side in zip(shape.eyes, ("right", "left")):
        out[f"eye_{side}_center"] = eye.centre.copy()
        inner = eye.margin(np.array([0.0]), True)[0]
        outer = eye.margin(np.array([1.0]), True)[0]
        top = eye.margin(np.array([0.45]), True)[0]
        bottom = eye.margin(np.array([0.55]), False)[0]
        for name, xy in (("inner", inner), ("outer", outer), ("top", top), ("bottom", bottom)):
            out[f"eye_{side}_{name}"] = on_face(*xy)
        sx = -1 if side == "right" else 1
        by = shape.brow_y
        out[f"brow_{side}_inner"] = on_face(sx * 1.3, float(by(1.3)))
        out[f"brow_{side}_outer"] = on_face(sx * 5.6, float(by(5.6)))
        out[f"mouth_corner_{side}"] = on_face(sx * m["half_width"], float(shape.mouth.seam_y(np.array([m["half_width"]]))[0]))
        out[f"cheek_{side}"] = on_face(sx * 4.4, 0.5)
    ys = float(shape.mouth.seam_y(np.array([0.0]))[0])
    out["upper_lip_inner"] = on_face(0.0, ys + 0.01)
    out["lower_lip_inner"] = on_face(0.0, ys - 0.01)
    out["upper_lip_outer"] = on_face(0.0, ys + float(shape.mouth.upper_red(np.array([0.0]))[0]))
    out["lower_lip_outer"] = on_face(0.0, ys - float(shape.mouth.lower_red(np.array([0.0]))[0]))
    out["nose_tip"] = on_face(0.0, params["nose"]["tip"][1])
    out["nose_bridge_base"] = on_face(0.0, -1.2)
    out["chin"] = on_face(0.0, -9.0)
    out["forehead_top"] = on_face(0.0, 8.5)
    out["jaw_pivot_right"] = np.array([-6.2, 0.2, -4.2])
    out["jaw_pivot_left"] = np.array([6.2, 0.2, -4.2])
    del e
    return out
