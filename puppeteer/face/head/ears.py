"""The ears: thick plates standing out from the sides of the head, their outer face in relief.

A real auricle is a thin curled cartilage with a gap behind it; a head cast along rays from its
centre (shape.py, build.py) can hold neither the gap nor the curl, because a ray through them
would leave the head more than once. So each ear is a plate filled in behind, down to the skull:
its outer face leans out towards the back (``flare``, the angle an ear stands off the head, so
the rim shows beyond the silhouette from the front), its outline is round at the top and
narrows to the lobe, and the outer face carries the relief a viewer reads as an ear: the rim
(helix) round the top and back, the groove inside it (scapha), the bowl (concha) with the ear
canal's pit at its front, the tragus before the pit, and a fleshy lobe without a rim.

The rays from the head centre reach the ears going outwards and backwards (about 25 degrees
back from +x) and roughly level, so the outer face must never rise towards the back, or
towards the top or bottom, more steeply than they do: every slope here is kept well under that
(the flare, the front edge, the walls of the bowl and the pit), while falling slopes (the back
edge, the backs of the ridges) may be steep. The numbers are in configs/face/head.toml [ears].
"""

from __future__ import annotations

import numpy as np


def _bump(d: np.ndarray, width: float) -> np.ndarray:
    return np.exp(-(d / width) ** 2)


def ear_coordinates(p: np.ndarray, e: dict):
    """(w, u, v) of points (..., 3): w out from the attachment (both ears through |x|), u
    towards the back of the ear and v along it, the top leaning back by ``tilt``."""
    cx, cy, cz = e["centre"]
    t = np.radians(e["tilt"])
    w = np.abs(p[..., 0]) - cx
    back, up = -(p[..., 2] - cz), p[..., 1] - cy
    u = back * np.cos(t) - up * np.sin(t)
    v = back * np.sin(t) + up * np.cos(t)
    return w, u, v


def outline(u: np.ndarray, v: np.ndarray, e: dict) -> np.ndarray:
    """Signed distance (cm, negative inside) to the ear's outline in its (u, v) plane.

    The outline is the hull of two circles, a large one for the upper ear (the helix's arc) and
    a small one for the lobe (an uneven capsule): round at the top, tapering to a round lobe.
    """
    (tu, tv, r1), (bu, bv, r2) = e["upper"], e["lower"]
    # a frame with the upper circle at the origin and the lobe's at (0, h) along its y
    ax, ay = bu - tu, bv - tv
    h = np.hypot(ax, ay)
    du, dv = ax / h, ay / h
    pu, pv = u - tu, v - tv
    px = np.abs(pu * dv - pv * du)
    py = pu * du + pv * dv
    b = (r1 - r2) / h
    a = np.sqrt(1 - b * b)
    k = -b * px + a * py
    d_mid = a * px + b * py - r1
    d_top = np.hypot(px, py) - r1
    d_bot = np.hypot(px, py - h) - r2
    return np.where(k < 0, d_top, np.where(k > a * h, d_bot, d_mid))


def outer_face(u: np.ndarray, v: np.ndarray, e: dict) -> np.ndarray:
    """How far (cm) the outer face of the ear stands out from the attachment at (u, v).

    The relief is laid out by the distance inside the outline, in cm, so the rim has the same
    width all round; its features are at least about two vertex spacings wide ([density] ears),
    or the mesh would only show them as lumps.
    """
    hv, hd = e["half_height"], e["half_depth"]
    t = -outline(u, v, e)
    vn = v / hv
    un = np.clip((u + hd) / (2 * hd), 0.0, 1.0)           # 0 at the front edge, 1 at the back
    w = e["base"] + np.tan(np.radians(e["flare"])) * 2 * hd * un
    # the lobe stands out less and is a smooth fleshy pad
    lobe = np.clip((-vn - 0.4) / 0.35, 0.0, 1.0)
    lobe = lobe * lobe * (3 - 2 * lobe)
    w = w * (1 - 0.35 * lobe) + e["lobe"] * lobe * _bump(t - 0.7, 0.6)
    # the helix: inside a rolled rim round the top and the back the ear is lowered (the scapha
    # and the fossa above the bowl); the rim fades out into the lobe and at the front below
    # the top, where its root (the crus) dives into the bowl
    rim_on = (1 - lobe) * np.clip((un - 0.1) / 0.3 + np.clip(vn - 0.3, 0, 1) * 2, 0.0, 1.0)
    depth, t0, t1 = e["helix"]
    s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
    w = w - depth * s * s * (3 - 2 * s) * rim_on
    # the antihelix: a ridge inside the rim, round the back and top of the bowl
    ah, ad, aw = e["antihelix"]
    w = w + ah * _bump(t - ad, aw) * rim_on * np.clip((vn + 0.45) / 0.3, 0, 1)
    # the concha, a bowl in front of the antihelix and below the helix's root; the tragus, a
    # small flap in front of it (the canal's pit is canal_dent)
    cu, cv, cd, cru, crv = e["concha"]
    w = w - cd * np.exp(-(((u - cu * hd) / (cru * hd)) ** 2 + ((v - cv * hv) / (crv * hv)) ** 2) ** 1.25)
    tu, tv, th, tr = e["tragus"]
    w = w + th * np.exp(-(((u - tu * hd) / tr) ** 2 + ((v - tv * hv) / (1.3 * tr)) ** 2))
    return w


def _softplus(x: np.ndarray, k: float) -> np.ndarray:
    return k * np.logaddexp(0.0, x / k)


def ear_height(u: np.ndarray, v: np.ndarray, e: dict) -> np.ndarray:
    """How far the ear's surface stands out from the attachment, beyond the outline as well.

    Beyond the outline the surface falls to the skull: gently at the front, where the ear
    joins the cheek and a ray from the centre meets the rise from in front (``ramp`` slopes
    per cm, front and back), steeply behind and above. The outline's edge is rounded over
    ``edge_round`` cm, the rolled rim of the helix.
    """
    front, back = e["ramp"]
    s = np.clip((u / e["half_depth"] + 0.35) / 0.7, 0.0, 1.0)
    ramp = front + (back - front) * s * s * (3 - 2 * s)
    return outer_face(u, v, e) - ramp * _softplus(outline(u, v, e), e["edge_round"])


def ear_field(p: np.ndarray, e: dict) -> np.ndarray:
    """Signed field of both ears (negative inside), to be joined to the head.

    The ear is a height field over its own (u, v) plane: w below the height is inside. The
    field is divided by the slope so that it measures distance, as the smooth union expects.
    """
    w, u, v = ear_coordinates(p, e)
    eps = 0.02
    h = ear_height(u, v, e)
    hu = (ear_height(u + eps, v, e) - h) / eps
    hv = (ear_height(u, v + eps, e) - h) / eps
    return np.maximum((w - h) / np.sqrt(1 + hu * hu + hv * hv), -w - 2.0)


def canal_dent(p: np.ndarray, e: dict) -> np.ndarray:
    """How much the head's field is raised (the surface pushed in) at the ear canal's pit.

    Added to the field after the ear is joined, so the pit goes into the side of the head as
    well, at the front of the bowl, where the concha meets the skull; a smooth dent, whose back
    wall the rays from the centre meet once.
    """
    w, u, v = ear_coordinates(p, e)
    pu, pv, pw, depth, radius = e["canal"]
    hv, hd = e["half_height"], e["half_depth"]
    return depth * np.exp(-((u - pu * hd) ** 2 + (v - pv * hv) ** 2 + (w - pw) ** 2) / radius ** 2)


def ear_plane_to_head(u: np.ndarray, v: np.ndarray, w: np.ndarray, e: dict) -> np.ndarray:
    """(n, 3) points of the subject's right ear (x < 0) at ear coordinates (w, u, v)."""
    cx, cy, cz = e["centre"]
    t = np.radians(e["tilt"])
    back = u * np.cos(t) + v * np.sin(t)
    up = -u * np.sin(t) + v * np.cos(t)
    return np.column_stack([-(cx + w), cy + up, cz - back])


def ear_rings(e: dict) -> np.ndarray:
    """(n, 3) points on rings round the right ear, along its outline and the relief inside it.

    Each ring is the outline offset to a depth of ``rings.depths`` (cm inside the outline,
    negative outside), with points ``rings.step`` apart along it. Laid along the rim, the groove
    and the ridge, vertices show them at level of detail 0, where scattered samples at the same
    count gave lumps (the skin is lit per vertex). The points are on the ear's height field;
    build.py casts rays through them onto the head.
    """
    r = e["rings"]
    (tu, tv, _), (bu, bv, _) = e["upper"], e["lower"]
    cu, cv = 0.5 * (tu + bu), 0.5 * (tv + bv)
    ang = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    du, dv = np.cos(ang), np.sin(ang)
    out = []
    for depth in r["depths"]:
        lo, hi = np.zeros_like(ang), np.full_like(ang, 8.0)
        for _ in range(40):          # the outline is convex about its middle: one crossing per ray
            mid = 0.5 * (lo + hi)
            inside = outline(cu + mid * du, cv + mid * dv, e) < -depth
            lo, hi = np.where(inside, mid, lo), np.where(inside, hi, mid)
        pu, pv = cu + lo * du, cv + lo * dv
        seg = np.hypot(np.diff(np.r_[pu, pu[:1]]), np.diff(np.r_[pv, pv[:1]]))
        s = np.r_[0, np.cumsum(seg)]
        n = max(int(round(s[-1] / r["step"])), 6)
        t = np.linspace(0, s[-1], n, endpoint=False)
        uu = np.interp(t, s, np.r_[pu, pu[:1]])
        vv = np.interp(t, s, np.r_[pv, pv[:1]])
        out.append(ear_plane_to_head(uu, vv, np.maximum(ear_height(uu, vv, e), 0.0), e))
    return np.vstack(out)
