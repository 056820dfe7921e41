"""The surface of the default head: a smooth implicit volume cast along rays from its centre.

The cranium, jaw and neck are ellipsoids and an elliptic cylinder joined by a smooth union; the
face is a height field z = h(x, y) over the front (a midline profile, a lateral recess, and the
features: nose, brows, eye sockets and lids, cheeks, lips, chin), joined to the skull by a smooth
union as well; the ears are plates standing out from the sides (ears.py). Why a height field for the face: every
feature is authored where a person looks at it, in the front view, and the lid and lip shapes
can be written down exactly where later stages need them (the lids wrap an ellipsoid about the
eyeball centre, which Parke's spherical lid mapping relies on).

The head is star-shaped about ``volume.centre``: a ray from there meets the surface once, so a
triangulation of ray directions on the unit sphere is a triangulation of the head
(see ``puppeteer.face.head.build``). All numbers come from ``configs/face/head.toml``.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PchipInterpolator

from puppeteer.face.head.ears import canal_dent, ear_field


def _pchip(points) -> PchipInterpolator:
    pts = np.asarray(sorted(points), dtype=float)
    return PchipInterpolator(pts[:, 0], pts[:, 1], extrapolate=True)


def _gauss(x, y, cx, cy, rx, ry):
    return np.exp(-(((x - cx) / rx) ** 2 + ((y - cy) / ry) ** 2))


def _soft_cap(d: np.ndarray, cap: float, k: float) -> np.ndarray:
    """d where it is under ``cap`` (or negative), easing to ``cap`` above it (a smooth minimum).

    How far the lid ellipsoid lies under the surrounding face. Towards the nose above the inner
    canthus the ellipsoid curves back while the face (nose side, brow) comes forward, and a lid
    sunk a centimetre under the face climbed to it within the blend band at a slope steeper
    than the rays from the head centre: the surface there faced down, away from the centre,
    and the triangulation of ray directions (build.py) folded over. Capped, the climb stays
    gentle; near the margin, where the lid is shallower than the cap, the lid is unchanged.
    """
    capped = -k * np.logaddexp(-d / k, -cap / k)
    return np.where(d > 0, np.minimum(capped, d), d)


def smooth_union(a: np.ndarray, b: np.ndarray, k: float) -> np.ndarray:
    """Polynomial smooth minimum of two signed fields (negative inside)."""
    h = np.clip(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)
    return b * (1 - h) + a * h - k * h * (1 - h)


def _ellipsoid(p: np.ndarray, centre, axes) -> np.ndarray:
    """Approximate signed distance to an ellipsoid (exact on the axes, good near the surface)."""
    q = (p - np.asarray(centre)) / np.asarray(axes)
    k0 = np.linalg.norm(q, axis=-1)
    k1 = np.linalg.norm(q / np.asarray(axes), axis=-1)
    return k0 * (k0 - 1.0) / np.maximum(k1, 1e-9)


def _ellipsoid_axes(p: np.ndarray, centre, axes: np.ndarray) -> np.ndarray:
    """As _ellipsoid, with per-point axes (..., 3)."""
    q = (p - np.asarray(centre)) / axes
    k0 = np.linalg.norm(q, axis=-1)
    k1 = np.linalg.norm(q / axes, axis=-1)
    return k0 * (k0 - 1.0) / np.maximum(k1, 1e-9)


class EyeShape:
    """One eye: the eyeball, the lid ellipsoid and the palpebral fissure (the lid margins)."""

    def __init__(self, p: dict, side: int) -> None:
        # side = -1 for the subject's right eye (at -x), +1 for the left.
        cx, cy, cz = p["centre"]
        self.side = side
        self.centre = np.array([side * cx, cy, cz])
        self.radius = p["radius"]
        self.lid_axes = np.array(p["lid_axes"])
        self.p = p

    def margin(self, t: np.ndarray, upper: bool) -> np.ndarray:
        """(n, 2) xy of a lid margin, t = 0 at the inner canthus to 1 at the outer."""
        p = self.p
        m = p["half_length"] * (1 - 2 * t)            # towards the nose positive
        x = self.centre[0] - self.side * m
        base = self.centre[1] + p["inner_y"] + (p["outer_y"] - p["inner_y"]) * t
        if upper:
            y = base + p["upper_height"] * np.sin(np.pi * t ** p["upper_skew"])
        else:
            y = base - p["lower_height"] * np.sin(np.pi * t ** p["lower_skew"])
        return np.stack([x, y], axis=-1)

    def lid_z(self, x, y):
        """z of the lid ellipsoid's front, and where it is defined."""
        ax, ay, az = self.lid_axes
        q = 1 - ((x - self.centre[0]) / ax) ** 2 - ((y - self.centre[1]) / ay) ** 2
        return self.centre[2] + az * np.sqrt(np.maximum(q, 0.0)), q


class MouthShape:
    """The lip seam, the vermilion borders and the lip relief."""

    def __init__(self, p: dict) -> None:
        self.p = p

    def seam_y(self, x):
        p = self.p
        u = np.clip(x / p["half_width"], -1.2, 1.2)
        return p["centre_y"] - p["seam_droop"] * u ** 2

    def upper_red(self, x):
        """Vermilion height of the upper lip at x (Cupid's bow)."""
        p = self.p
        u = np.clip(np.abs(x) / p["half_width"], 0, 1)
        bow = p["bow"] * (np.exp(-((np.abs(x) - p["bow_x"]) / 0.35) ** 2) - 0.6 * np.exp(-(x / 0.22) ** 2))
        return (p["upper_red"] * (1 - u ** 2.2) ** 0.8 + bow * (1 - u)) + 0.04

    def lower_red(self, x):
        p = self.p
        u = np.clip(np.abs(x) / p["half_width"], 0, 1)
        return p["lower_red"] * (1 - u ** 2.0) ** 0.75 + 0.04


class HeadShape:
    """Evaluate the head surface: the face height field, the volume, and rays cast onto it."""

    def __init__(self, params: dict) -> None:
        self.params = params
        v, f = params["volume"], params["face"]
        self.centre = np.array(v["centre"], dtype=float)
        self.profile = _pchip(f["profile"])
        self.half_width = _pchip(f["half_width"])
        self.recess = _pchip(f["recess"])
        n = params["nose"]
        self.nose_height = _pchip(n["height"])
        self.nose_width = _pchip(n["width"])
        self.brow_y = _pchip(params["brow"]["ridge_y"])
        self._skull_widening = _pchip(v["skull_widening"])
        heights = [y for y, _ in v["skull_widening"]]
        self._widening_span = (float(min(heights)), float(max(heights)))
        self.eyes = (EyeShape(params["eyes"], -1), EyeShape(params["eyes"], +1))
        self.mouth = MouthShape(params["mouth"])

    # -- the face height field ----------------------------------------------------------------
    def face_height(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        P = self.params
        f = P["face"]
        w = np.maximum(self.half_width(np.clip(y, -10.5, 11)), 0.5)
        u = np.abs(x) / w
        uc = np.minimum(u, 1.0)
        h = self.profile(y) - self.recess(y) * (1 - np.sqrt(1 - 0.985 * uc ** 2))
        sink = np.clip((u - f["sink_from"]) / (1.0 - f["sink_from"]), 0, None)
        h = h - f["sink_depth"] * sink ** 2
        ch_, cr_, cy0_, cy1_ = f["central"]
        h = h + ch_ * np.exp(-(x / cr_) ** 2) * np.clip((y - cy0_) / 2.0, 0, 1) * np.clip((cy1_ - y) / 2.0, 0, 1)
        ax = np.abs(x)

        # nose
        n = P["nose"]
        y_lo, y_hi = self.nose_height.x[0], self.nose_height.x[-1]   # the height is 0 at both ends
        yn = np.clip(y, y_lo, y_hi)
        inside = (y > y_lo) & (y < y_hi)
        nw = self.nose_width(yn)
        # the dorsum flat-topped (a power over 2), so that its sides turn at the dorsal lines
        # a viewer reads from the front, rather than rounding off from a ridge
        h = h + np.where(inside, np.maximum(self.nose_height(yn), 0)
                         * np.exp(-1.4 * (ax / nw) ** n["dorsum_power"]), 0.0)
        tx, ty, th, trx, try_ = n["tip"]
        h = h + th * _gauss(x, y, tx, ty, trx, try_)
        alx, aly, alh, alrx, alry = n["ala"]
        ala = _gauss(ax, y, alx, aly, alrx, alry)
        h = h + alh * ala
        ring = _gauss(ax, y, alx + 0.15, aly + 0.05, alrx * 1.5, alry * 1.45) - ala
        h = h - n["ala_groove"] * np.maximum(ring, 0) * (y > aly - 0.6)
        # the nostrils: dents in the underside of the nose, either side of the columella; the
        # rays from the head centre meet the underside going down and forwards, once
        nx_, ny_, nd_, nrx_, nry_ = n["nostril"]
        h = h - nd_ * _gauss(ax, y, nx_, ny_, nrx_, nry_)

        # brows and forehead
        b = P["brow"]
        by = self.brow_y(np.clip(ax, 0.4, 6.0))
        win = np.clip((6.4 - ax) / 1.2, 0, 1)
        h = h + b["ridge_height"] * np.exp(-((y - by) / b["ridge_width"]) ** 2) * win
        gx, gy, gh, grx, gry = b["glabella"]
        h = h + gh * _gauss(x, y, gx, gy, grx, gry)

        # cheeks
        c = P["cheeks"]
        for key in ("bone", "fat"):
            cx, cy, ch, crx, cry = c[key]
            h = h + ch * _gauss(ax, y, cx, cy, crx, cry)
        a = np.array(c["nasolabial_from"])
        bvec = np.array(c["nasolabial_to"]) - a
        L = np.linalg.norm(bvec)
        along = ((ax - a[0]) * bvec[0] + (y - a[1]) * bvec[1]) / L
        across = ((ax - a[0]) * bvec[1] - (y - a[1]) * bvec[0]) / L   # >0 lateral
        wl = np.clip(along / 0.8, 0, 1) * np.clip((L + 0.5 - along) / 1.5, 0, 1)
        h = h + c["nasolabial_step"] * wl * (0.5 + 0.5 * np.tanh(across / 0.3))

        # eyes: sockets, then lids wrapping the lid ellipsoid, crease above the upper lid
        e = P["eyes"]
        nx_, ny_, nd_, nrx_, nry_ = e["nasal_slope"]
        h = h - nd_ * _gauss(ax, y, nx_, ny_, nrx_, nry_)
        for eye in self.eyes:       # both sockets before either lid, so the result is symmetric
            h = h - e["socket_depth"] * _gauss(x, y, eye.centre[0], eye.centre[1] + 0.2, *e["socket_radius"])
        for eye in self.eyes:
            ex, ey, _ = eye.centre
            lz, q = eye.lid_z(x, y)
            # weight 1 within blend_inner of the opening, 0 beyond blend_outer (cm, roughly)
            dx, dy = x - ex, y - ey
            hl, hv = e["half_length"], 0.5 * (e["upper_height"] + e["lower_height"])
            r_in = np.sqrt((dx / (hl + e["blend_inner"])) ** 2 + (dy / (hv + e["blend_inner"])) ** 2)
            r_out = np.sqrt((dx / (hl + e["blend_outer"])) ** 2 + (dy / (hv + e["blend_outer"])) ** 2)
            wgt = np.clip((1 - r_out) / np.maximum((1 - r_out) + (r_in - 1), 1e-9), 0, 1)
            wgt = np.where(r_in <= 1, 1.0, np.where(r_out >= 1, 0.0, wgt))
            wgt = wgt * wgt * (3 - 2 * wgt) * np.clip(q / 0.5, 0, 1)
            h = h - wgt * _soft_cap(h - lz, e["lid_depth"], 0.1)
            t = np.clip(0.5 * (1 - (ex - x) * eye.side / e["half_length"]), 0, 1)
            up = eye.margin(t, upper=True)[..., 1]
            h = h - e["crease_depth"] * np.exp(-((y - up - e["crease_offset"]) / 0.22) ** 2) \
                * np.sin(np.pi * t) ** 0.7 * (np.abs((x - ex)) < e["half_length"] * 1.15)

        # lips
        m = P["mouth"]
        mo = self.mouth
        ys = mo.seam_y(x)
        ur, lr = mo.upper_red(x), mo.lower_red(x)
        um = np.clip(ax / m["half_width"], 0, 1.3)
        lat = np.clip(1 - um ** 2, 0, 1) ** 0.6
        vu = (y - ys) / ur
        vl = (ys - y) / lr
        upper = np.where((vu >= 0) & (vu <= 1.6),
                         m["upper_fullness"] * np.sin(np.pi * np.clip(vu, 0, 1) ** 0.8) ** 0.7
                         - m["roll_in"] * np.clip(1 - vu / 0.35, 0, 1) ** 2, 0.0)
        upper = upper + np.where(vu > 1, 0.07 * np.exp(-((vu - 1) / 0.15) ** 2), 0)   # white roll
        lower = np.where((vl >= 0) & (vl <= 1.6),
                         m["lower_fullness"] * np.sin(np.pi * np.clip(vl, 0, 1) ** 1.1) ** 0.6
                         - m["roll_in"] * np.clip(1 - vl / 0.3, 0, 1) ** 2, 0.0)
        h = h + lat * (upper + lower)
        near = np.exp(-((y - ys) / 1.6) ** 2)
        h = h - m["arch"] * (np.minimum(ax, 3.5) / m["half_width"]) ** 2 * near * 0.5
        h = h - m["corner_recess"] * _gauss(ax, y, m["half_width"], m["centre_y"] - m["seam_droop"], 0.45, 0.4)
        h = h + 0.15 * _gauss(ax, y, m["half_width"] + 0.5, m["centre_y"] - 0.1, 0.5, 0.6)   # modiolus
        ph = np.exp(-((ax - 0.42) / 0.17) ** 2) * np.clip((y - ys - ur) / 0.3, 0, 1) * (y < -1.7)
        h = h + m["philtrum"] * ph

        # chin
        ch = P["chin"]
        cx, cy, chh, crx, cry = ch["bump"]
        h = h + chh * _gauss(x, y, cx, cy, crx, cry)
        h = h - ch["sulcus_depth"] * np.exp(-((y - ch["sulcus_y"]) / 0.5) ** 2) * np.exp(-(x / 1.8) ** 2)

        # above and below the face the height field gives way to the skull and the neck
        h = h - 6.0 * np.maximum(y - f["top"], 0) ** 2 - 6.0 * np.maximum(f["bottom"] - y, 0) ** 2
        return h

    # -- the volume -----------------------------------------------------------------------------
    def field(self, p: np.ndarray) -> np.ndarray:
        """Signed field of the head volume at points p (..., 3): negative inside."""
        v = self.params["volume"]
        x, y, z = p[..., 0], p[..., 1], p[..., 2]
        # the cranium is egg-shaped: shorter in front (behind the face) than at the back, and
        # widest above the ears (the parietal bones), the temples a little and the sides at the
        # cheekbones and the jaw more narrow (seen from the front a plain ellipsoid about the
        # skull's centre was widest at eye level: a head wider at the cheeks than the temples)
        ax_s = np.array(v["skull_axes"], dtype=float)
        front = p[..., 2:3] > v["skull_centre"][2]
        axes = np.where(front, [ax_s[0], ax_s[1], v["skull_front"]], ax_s)
        axes = axes * np.ones(p.shape)
        axes[..., 0] *= self._skull_widening(np.clip(y, *self._widening_span))
        skull = _ellipsoid_axes(p, v["skull_centre"], axes)
        jaw = _ellipsoid(p, v["jaw_centre"], v["jaw_axes"])
        nx, nz = v["neck_centre"]
        rx, rz = v["neck_radii"]
        rr = np.sqrt(((x - nx) / rx) ** 2 + ((z - nz) / rz) ** 2)
        taper = 1.0 + 0.012 * np.clip(v["neck_top"] - y, 0, None)
        neck = (rr / taper - 1) * min(rx, rz)
        neck = -smooth_union(-neck, -(v["neck_bottom"] - y), 1.2)       # rounded bottom edge
        neck = np.maximum(neck, y - v["neck_top"] - 2.0)
        body = smooth_union(smooth_union(skull, jaw, v["blend"]), neck, v["blend"])
        # the ears (ears.py), both at once through |x|, so the union stays mirror-symmetric
        e = self.params["ears"]
        body = smooth_union(body, ear_field(p, e), e["blend"]) + canal_dent(p, e)
        # the face slab in front of the skull; behind the middle of the face the skull is carved
        # back so that it never shows through the eye sockets or around the mouth
        f = self.params["face"]
        cx, cy, rx, ry = f["carve"]
        qm = np.sqrt((x / rx) ** 2 + ((y - cy) / ry) ** 2)
        wm = np.clip((1.3 - qm) / 0.3, 0, 1)
        # The face height field (four evaluations for the slab and its slope, four fifths of the
        # head build's CPU) is evaluated only where it can change the result: where the skull is
        # carved (wm > 0), and where the slab's back face alone does not already put the union at
        # the body. Since face >= face_back - z, the union's blend weight computed from the back
        # face is a lower bound of the real one (every step is monotonic in IEEE arithmetic); where
        # that bound is already 1 the union is the body exactly, whatever the face. Elsewhere the
        # same elementwise operations run on the same numbers, so the field is the same bit for bit.
        back = v["face_back"] - z
        k = v["face_blend"]
        need = (wm > 0) | (np.clip(0.5 + 0.5 * (back - body) / k, 0.0, 1.0) < 1.0)
        face = back.copy()
        if need.any():
            xs, ys, zs, bs, ws = x[need], y[need], z[need], body[need], wm[need]
            eps = 0.02
            h = self.face_height(xs, ys)
            bs = bs + ws * np.maximum(zs - h + f["carve_depth"] - bs, 0)
            body[need] = bs
            # The slope (three more evaluations) only divides z - h by sqrt(1 + slope^2) >= 1,
            # which in IEEE arithmetic too leaves it at least min(z - h, 0): where that bound
            # (or the back face) already gives the union a blend weight of 1, the union is the
            # body exactly, and the bound stands in for the slab's distance.
            zh, bk = zs - h, back[need]
            low = np.maximum(np.minimum(zh, 0.0), bk)
            slope = np.clip(0.5 + 0.5 * (low - bs) / k, 0.0, 1.0) < 1.0
            fs = low
            if slope.any():
                xg, yg = xs[slope], ys[slope]
                hx = (self.face_height(xg + eps, yg) - self.face_height(xg - eps, yg)) / (2 * eps)
                hy = (self.face_height(xg, yg + eps) - h[slope]) / eps
                fs[slope] = np.maximum(zh[slope] / np.sqrt(1 + hx * hx + hy * hy), bk[slope])
            face[need] = fs
        return smooth_union(body, face, k)

    def cast(self, directions: np.ndarray, r_max: float = 28.0, coarse: int = 70,
             iterations: int = 22) -> np.ndarray:
        """Points where rays from the centre along unit ``directions`` (n, 3) leave the head."""
        d = np.asarray(directions, dtype=float)
        out = np.empty_like(d)
        for start in range(0, len(d), 4096):
            dd = d[start:start + 4096]
            rs = np.linspace(0.5, r_max, coarse)
            pts = self.centre + rs[None, :, None] * dd[:, None, :]
            f = self.field(pts)
            inside = f < 0
            # outermost inside sample along each ray
            last = coarse - 1 - np.argmax(inside[:, ::-1], axis=1)
            lo = rs[last]
            hi = rs[np.minimum(last + 1, coarse - 1)]
            for _ in range(iterations):
                mid = 0.5 * (lo + hi)
                fm = self.field(self.centre + mid[:, None] * dd)
                lo = np.where(fm < 0, mid, lo)
                hi = np.where(fm < 0, hi, mid)
            out[start:start + 4096] = self.centre + (0.5 * (lo + hi))[:, None] * dd
        return out
