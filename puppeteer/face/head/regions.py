"""Assign the eleven regions and three sub-regions of paper 2.1 to the default head's vertices,
and the per-vertex tints (lips; brow coordinates, which also draw the lash lines) of the skin.

Rules in the front plane, on each vertex's authored (x, y) (before the lip seam is closed), so
that they hold for every level of detail: the lower face lies below the lip seam and a line from
the mouth corner back towards the ear (what the jaw carries); the eyelid regions are bands along
each lid margin, the upper one reaching to just below the brow; the upper face is the brows and
forehead; the middle face is the rest of the front (cheeks, nose, upper lip); the rest of the
head (cranium, ears, neck) is region 11.
"""

from __future__ import annotations

import numpy as np

from puppeteer.face.head import loops as L
from puppeteer.face.head.shape import HeadShape
from puppeteer.face.mesh import NO_BROW, REGION_NUMBER


def _side_number(base: str, x: np.ndarray) -> np.ndarray:
    right = REGION_NUMBER[f"right_{base}"]
    left = REGION_NUMBER[f"left_{base}"]
    return np.where(x < 0, right, left)


def lip_bounds(shape: HeadShape, x: np.ndarray, params: dict):
    """Seam y, upper and lower vermilion border y at x, and the lips' half-width."""
    m, ml = params["mouth"], params["mouth_loops"]
    xc = m["half_width"] + ml["border_overhang"]
    s = np.clip(np.abs(x) / xc, 0, 1)
    taper = np.clip(1 - s ** 6, 0.15, 1)
    ys = shape.mouth.seam_y(x)
    xm = np.clip(x, -xc, xc)
    return ys, ys + shape.mouth.upper_red(xm) * taper, ys - shape.mouth.lower_red(xm) * taper, xc


def assign_regions(shape: HeadShape, xy: np.ndarray, verts: np.ndarray, labels: dict, params: dict):
    x, y = xy[:, 0], xy[:, 1]
    z = verts[:, 2]
    ax = np.abs(x)
    region = np.full(len(x), REGION_NUMBER["rest_of_head"], dtype=np.int64)
    face = (z > -0.8) & (y < 10.2) & (y > -12.5) & (ax < 6.7)
    face |= (z > -2.0) & (y < -8.0) & (y > -12.5) & (ax < 5.5)     # under the chin moves with the jaw

    m = params["mouth"]
    ys, yu, yl, xc = lip_bounds(shape, x, params)
    corner_y = float(shape.mouth.seam_y(np.array([m["half_width"]]))[0])
    jaw_line = np.where(ax <= m["half_width"], ys, corner_y + (ax - m["half_width"]) * 0.55)
    mouth_loop = labels["kind"] == 2
    lower = np.where(mouth_loop & (ax < xc + 0.05), ~labels["upper"], y < jaw_line)
    middle = face.copy()
    region[face] = _side_number("middle_face", x)[face]
    lf = face & lower
    region[lf] = _side_number("lower_face", x)[lf]

    # brows and forehead
    by = shape.brow_y(np.clip(ax, 0.4, 6.0))
    brow_low = by - params["brows"]["half_thickness_inner"] - 0.3
    upper_face = face & ~lower & ((y > brow_low) | ((ax < 1.3) & (y > 3.9)))
    region[upper_face] = _side_number("upper_face", x)[upper_face]

    # eyelids: bands along the margins of both eyes
    e = params["eyes"]
    for eye in shape.eyes:
        hole = eye_hole = None
        del hole
        t = np.linspace(0, 1, 200)
        up = eye.margin(t, True)
        lo = eye.margin(t[::-1], False)
        eye_hole = np.vstack([up, lo])
        d = L.polygon_distance(xy, eye_hole)
        same_side = np.sign(x) == np.sign(eye.centre[0])
        tt = np.clip(0.5 * (1 - (eye.centre[0] - x) * eye.side / e["half_length"]), 0, 1)
        canthal = eye.centre[1] + e["inner_y"] + (e["outer_y"] - e["inner_y"]) * tt
        is_loop0 = (labels["kind"] == 1) & (labels["ring"] == 0)
        above = np.where(is_loop0, labels["upper"], y >= canthal)
        upper_lid = face & same_side & above & (d < params["lids"]["upper_extent"]) & (y < by - 0.55)
        lower_lid = face & same_side & ~above & (d < params["lids"]["lower_extent"])
        lower_lid &= ax > 0.9
        region[upper_lid] = _side_number("upper_eyelid", x)[upper_lid]
        region[lower_lid] = _side_number("lower_eyelid", x)[lower_lid]
    del middle

    sub = {}
    lip_x = ax <= xc + 0.25
    sub["upper_lip"] = face & lip_x & ~lower & (y <= yu + 0.25) & (y >= ys - 0.05)
    sub["lower_lip"] = face & lip_x & lower & (y >= yl - 0.3) & (y <= ys + 0.05)
    b = params["brows"]
    half = brow_half_thickness(ax, b)
    sub["eyebrows"] = (np.isin(region, [REGION_NUMBER["right_upper_face"], REGION_NUMBER["left_upper_face"]])
                       & (ax > b["inner_x"] - 0.1) & (ax < b["outer_x"] + 0.1) & (np.abs(y - by) < half + 0.1))
    return region, sub


def brow_half_thickness(ax: np.ndarray, b: dict) -> np.ndarray:
    f = np.clip((ax - b["inner_x"]) / (b["outer_x"] - b["inner_x"]), 0, 1)
    return b["half_thickness_inner"] * (1 - f) + b["half_thickness_outer"] * f


def lip_tint(shape: HeadShape, xy, verts, labels, params) -> np.ndarray:
    """1 on the red of the lips, 0 on skin; soft at the vermilion border."""
    x, y = xy[:, 0], xy[:, 1]
    ys, yu, yl, xc = lip_bounds(shape, x, params)
    soft = 0.06
    w = np.clip((yu - y) / soft + 0.5, 0, 1) * np.clip((y - yl) / soft + 0.5, 0, 1)
    w *= np.clip((params["mouth"]["half_width"] + 0.08 - np.abs(x)) / 0.2, 0, 1)
    w *= verts[:, 2] > 0
    return w


def brow_tint(shape: HeadShape, xy, verts, params) -> np.ndarray:
    """(N, 2) brow coordinates: across the band (0 on its centre line, +-1 at its edges) and
    beyond its ends (0 along the brow, 1 a taper length past an end).

    Coordinates, not weights, so the shader draws the brow's edge per pixel from their
    interpolated values (length < 1 is brow): a crisp, smooth edge whatever the vertex spacing,
    where a per-vertex weight would blur into a zig-zag. Both are continuous everywhere; away from
    the front of the face ``beyond`` rises to NO_BROW.
    """
    b = params["brows"]
    x, y, z = xy[:, 0], xy[:, 1], verts[:, 2]
    ax = np.abs(x)
    by = shape.brow_y(np.clip(ax, 0.4, 6.0)) + b["lift"]
    half = brow_half_thickness(np.clip(ax, b["inner_x"], b["outer_x"]), b)
    across = (y - by) / np.maximum(half, 1e-3)
    beyond = np.maximum(np.maximum(b["inner_x"] - ax, 0) / 0.25, np.maximum(ax - b["outer_x"], 0) / 0.45)
    beyond = np.maximum(beyond, np.clip((1.5 - z) * 2.0, 0, None))
    out = np.stack([across, beyond], axis=1) / b["density"]
    return np.clip(out, -NO_BROW, NO_BROW)


def lash_tint(shape: HeadShape, xy, labels, params) -> np.ndarray:
    """(N, 2) brow coordinates that draw the lash lines along the lid margins (NO_BROW elsewhere).

    Without lashes an open eye is a cut into the eyeball and a closed one a featureless bulge;
    the lash line is what a viewer reads both by. It is drawn by the brow band of the skin shader
    (dark, matte, per pixel where the coordinates' length is below 1): the margin vertices (ring
    0 of the eye loops) get a short coordinate, the next ring a longer one of the same sign as
    the skin's own (below the brows ``across`` is negative), so the band covers a thin strip along
    the margin and never crosses zero again further out. Denser and wider on the upper lid,
    fainter towards the inner canthus.
    """
    lids = params["lids"]
    e = params["eyes"]
    x = xy[:, 0]
    out = np.full((len(x), 2), NO_BROW)
    on_loop = labels["kind"] == 1
    for eye in shape.eyes:
        mine = on_loop & (np.sign(x) == np.sign(eye.centre[0]))
        t = np.clip(0.5 * (1 - (eye.centre[0] - x) * eye.side / e["half_length"]), 0, 1)
        taper = np.sqrt(np.clip(t / 0.35, 0, 1))        # 0 at the inner canthus, 1 from a third in
        for ring, key in ((0, "lash_margin"), (1, "lash_ring")):
            upper, lower = lids[key]
            value = np.where(labels["upper"], upper, lower)
            value = value + (lids["lash_margin"][1] - value) * (1 - taper) if ring == 0 else value
            sel = mine & (labels["ring"] == ring)
            out[sel, 0] = -value[sel]
            out[sel, 1] = 0.0
    return out
