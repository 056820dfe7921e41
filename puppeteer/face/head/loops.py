"""Edge loops around the eyes and the mouth, in the front (x, y) plane.

Concentric loops of vertices around each eye opening and around the mouth give the mesh the
ring structure a face needs to deform well (lids slide, lips purse) and make the openings
exact: the innermost eye loop is the lid margin, the innermost mouth loop is the lip seam, a
thin lens whose upper and lower branches are separate vertices (so the mouth can open) and that
``build`` closes to a small parting in 3D. Each loop is returned with labels saying which
branch (upper/lower) and which ring every point belongs to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puppeteer.face.head.shape import EyeShape, MouthShape


@dataclass
class Loops:
    """Points of a family of loops. xy: (n, 2); ring: (n,) ring index (0 = opening);
    upper: (n,) bool upper branch; hole: (m, 2) polygon of the opening."""

    xy: np.ndarray
    ring: np.ndarray
    upper: np.ndarray
    hole: np.ndarray
    outer: np.ndarray    # polygon of the outermost ring


def _resample(poly: np.ndarray, n: int) -> np.ndarray:
    """n points evenly spaced by arc length along a closed polygon."""
    closed = np.vstack([poly, poly[:1]])
    seg = np.linalg.norm(np.diff(closed, axis=0), axis=1)
    s = np.concatenate([[0], np.cumsum(seg)])
    t = np.linspace(0, s[-1], n, endpoint=False)
    return np.stack([np.interp(t, s, closed[:, 0]), np.interp(t, s, closed[:, 1])], axis=1)


def _offset(poly: np.ndarray, d: float) -> np.ndarray:
    """Offset a closed counter-clockwise polygon outwards by d along smoothed vertex normals."""
    prev, nxt = np.roll(poly, 1, axis=0), np.roll(poly, -1, axis=0)
    tang = nxt - prev
    normal = np.stack([tang[:, 1], -tang[:, 0]], axis=1)
    for _ in range(3):   # smooth the normals so corners fan out gradually
        normal = normal + 0.5 * (np.roll(normal, 1, axis=0) + np.roll(normal, -1, axis=0))
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    return poly + d * normal


def _ccw(poly: np.ndarray) -> np.ndarray:
    x, y = poly[:, 0], poly[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    return poly if area > 0 else poly[::-1]


def eye_loops(eye: EyeShape, offsets, counts) -> Loops:
    """Rings around one eye opening: ring 0 is the lid margin (the hole's boundary)."""
    n0 = counts[0]
    half = n0 // 2
    t = np.linspace(0, 1, half + 1)
    upper = eye.margin(t, upper=True)                  # inner canthus -> outer canthus
    lower = eye.margin(t[::-1][1:-1], upper=False)     # back, without the canthi
    margin = np.vstack([upper, lower])
    is_upper = np.r_[np.ones(len(upper), bool), np.zeros(len(lower), bool)]
    margin_ccw = _ccw(margin)
    flipped = margin_ccw is not margin
    if flipped:
        is_upper = is_upper[::-1]
    pts, ring, up = [margin_ccw], [np.zeros(len(margin), int)], [is_upper]
    cy = eye.centre[1] + 0.5 * (eye.p["inner_y"] + eye.p["outer_y"])
    dense = np.vstack([_resample(margin_ccw, 400)])
    outer = margin_ccw
    for k, (d, n) in enumerate(zip(offsets[1:], counts[1:]), start=1):
        ringpts = _resample(_offset(dense, d), n)
        pts.append(ringpts)
        ring.append(np.full(n, k))
        up.append(ringpts[:, 1] >= cy)
        outer = ringpts
    return Loops(np.vstack(pts), np.concatenate(ring), np.concatenate(up), margin_ccw, outer)


def _branch_s(n: int) -> np.ndarray:
    """n parameters in (-1, 1), symmetric, none at 0 for even n, sparser towards the corners."""
    u = (np.arange(n) + 0.5) / n * 2 - 1
    return 0.55 * u + 0.45 * (2 / np.pi) * np.arcsin(u)


def _cap(x: np.ndarray, w: float, radius: float) -> np.ndarray:
    """Height above the seam of a circle of ``radius`` about a lens tip (at |x| = w), 0 off it."""
    return np.sqrt(np.clip(radius ** 2 - (np.abs(x) - w) ** 2, 0, None))


def mouth_loops(mouth: MouthShape, p: dict) -> Loops:
    """Loops around the mouth: the seam lens, rings across the red of the lips, skin rings.

    Across the middle of the lips the red rings divide the vermilion evenly. Towards a corner
    the vermilion pinches to nothing and the lens is as tall as the red, so rings following it
    would be nested thin wedges, offset along their own axis: the triangles between them are
    slivers (3D angles under 2 degrees) that fold over when the seam is closed. Instead ring k
    wraps the lens tip at ``k * corner_step``: its corner lies that far beyond the tip and its
    points keep at least that distance from the tip (a circle about it), so around each corner
    the rings and the columns form a fan of well-shaped cells. The skin rings grow from the
    outermost red ring.
    """
    w = p["half_width"]
    gap = p["lens_gap"]
    n = p["loop_points"]           # per branch, even (no vertex on the midline)
    s = _branch_s(n)
    red_rings = p["red_rings"]
    step = p["corner_step"]
    pts, ring, up = [], [], []

    def add(xs, yu, yl, k, xc):
        # one loop: the two corners at (+-xc, seam) and the two branches
        ys_c = mouth.seam_y(np.array([xc]))[0] - 0.0
        loop_xy = np.vstack([np.stack([xs, yu], 1), [[xc, ys_c]], np.stack([xs[::-1], yl[::-1]], 1), [[-xc, ys_c]]])
        lab = np.r_[np.ones(n, bool), False, np.zeros(n, bool), False]
        pts.append(loop_xy)
        ring.append(np.full(len(loop_xy), k))
        up.append(lab)
        return loop_xy

    # ring 0: the lens between the upper and lower inner lines
    x0 = s * w
    g = gap * np.sqrt(np.clip(1 - s ** 2, 0, 1))
    ys0 = mouth.seam_y(x0)
    hole = add(x0, ys0 + g / 2, ys0 - g / 2, 0, w)
    # rings across the vermilion, to the border (which reaches a little past the corner)
    reach = max(p["border_overhang"], red_rings * step)     # the outermost red ring's corner
    for k in range(1, red_rings + 1):
        f = k / red_rings
        radius = max(p["border_overhang"] * f, k * step)
        xc = w + radius
        xs = s * xc
        ysk = mouth.seam_y(xs)
        gk = gap * np.sqrt(np.clip(1 - s ** 2, 0, 1)) * (1 - f)
        cap = _cap(xs, w, radius)
        yu = ysk + np.maximum(gk / 2 + f * mouth.upper_red(xs) * np.clip(1 - np.abs(s) ** 6, 0.15, 1), cap)
        yl = ysk - np.maximum(gk / 2 + f * mouth.lower_red(xs) * np.clip(1 - np.abs(s) ** 6, 0.15, 1), cap)
        border = add(xs, yu, yl, k, xc)
    # skin rings, growing and rounding out
    outer = border
    for j, d in enumerate(p["skin_offsets"], start=red_rings + 1):
        xc = w + reach + 1.15 * d
        xs = s * xc
        cap = _cap(s * (w + reach), w, reach)
        base_u = mouth.seam_y(xs) + np.maximum(mouth.upper_red(xs / xc * w) * np.clip(1 - np.abs(s) ** 6, 0.15, 1), cap)
        base_l = mouth.seam_y(xs) - np.maximum(mouth.lower_red(xs / xc * w) * np.clip(1 - np.abs(s) ** 6, 0.15, 1), cap)
        env = np.sqrt(np.clip(1 - s ** 2, 0, 1))
        yu = base_u + d * (0.35 + 0.65 * env)
        yl = base_l - d * (0.35 + 0.65 * env)
        outer = add(xs, yu, yl, j, xc)
    return Loops(np.vstack(pts), np.concatenate(ring), np.concatenate(up), hole, outer)


def inside(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test for (n, 2) points against a closed (m, 2) polygon."""
    x, y = points[:, 0:1], points[:, 1:2]
    x1, y1 = poly[:, 0], poly[:, 1]
    x2, y2 = np.roll(x1, -1), np.roll(y1, -1)
    cond = (y1 > y) != (y2 > y)
    xint = x1 + (y - y1) * (x2 - x1) / np.where(y2 == y1, 1e-12, y2 - y1)
    return np.count_nonzero(cond & (x < xint), axis=1) % 2 == 1


def polygon_distance(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance from (n, 2) points to the edges of a closed polygon."""
    a = poly
    b = np.roll(poly, -1, axis=0)
    ab = b - a
    ap = points[:, None, :] - a[None]
    t = np.clip((ap * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0, 1)
    d = ap - t[..., None] * ab
    return np.sqrt((d * d).sum(-1)).min(axis=1)


def ring_grid_triangles(xy: np.ndarray, ring: np.ndarray, upper: np.ndarray, members: np.ndarray) -> np.ndarray:
    """(T, 3) triangles between consecutive mouth rings, quad by quad, consistently oriented.

    Every quad is split the same way round, so each inner edge runs once in each direction;
    which sense is outwards is left to the caller, who turns the grid as a whole.

    The mouth rings all have the same number of points at the same places along the mouth
    (``mouth_loops``), so the annulus between the seam lens and the outermost ring is a regular
    grid. Triangulating it as one keeps every edge along the rings and across them, and none
    across the lens: a triangulation of the points alone (the convex hull of their rays) joins
    the lens's two branches near the corners, where the lens is thinner than the spacing of its
    points, and the mouth would open only between those joins. ``members`` are the indices of
    the mouth-loop vertices; ``xy`` their authored (unclosed) positions.
    """
    rows = []
    for k in range(int(ring[members].max()) + 1):
        idx = members[ring[members] == k]
        x = xy[idx, 0]
        reach = np.abs(x).max()
        angle = np.arccos(np.clip(-x / reach, -1.0, 1.0))
        angle = np.where(upper[idx], angle, (2.0 * np.pi - angle) % (2.0 * np.pi))
        rows.append(idx[np.argsort(angle, kind="stable")])
    if len({len(r) for r in rows}) != 1:
        raise ValueError("mouth rings differ in size; they cannot be joined quad by quad")
    grid = np.array(rows)
    a, b = grid[:-1], np.roll(grid[:-1], -1, axis=1)
    c, d = grid[1:], np.roll(grid[1:], -1, axis=1)
    # of each quad's two diagonals take the shorter (in the authored plane)
    ad = np.linalg.norm(xy[a] - xy[d], axis=-1)
    bc = np.linalg.norm(xy[b] - xy[c], axis=-1)
    short = (ad <= bc)[..., None]
    first = np.where(short, np.stack([a, b, d], -1), np.stack([a, b, c], -1))
    second = np.where(short, np.stack([a, d, c], -1), np.stack([b, d, c], -1))
    return np.concatenate([first.reshape(-1, 3), second.reshape(-1, 3)])


def ordered_boundary(triangles: np.ndarray, near: np.ndarray) -> np.ndarray:
    """The boundary loop of ``triangles`` through the vertices ``near`` (bool), in order.

    Boundary edges are those of one triangle; the loop is walked edge by edge from a vertex of
    ``near`` (every vertex of the loop has exactly two boundary edges in a manifold mesh).
    """
    edges = np.sort(triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    boundary = unique[counts == 1]
    neighbours: dict[int, list[int]] = {}
    for a, b in boundary:
        neighbours.setdefault(int(a), []).append(int(b))
        neighbours.setdefault(int(b), []).append(int(a))
    start = next(v for v in neighbours if near[v])
    loop, prev, cur = [start], -1, start
    while True:
        nxt = next(n for n in neighbours[cur] if n != prev)
        if nxt == start:
            return np.array(loop)
        loop.append(nxt)
        prev, cur = cur, nxt


def zip_loops(inner: np.ndarray, outer: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """(T, 3) triangles filling the strip between two closed loops running the same way round.

    Walks both loops together from their closest pair, each time taking the shorter of the two
    possible new edges (the classic contour-stitching rule). The strip comes consistently
    oriented; which sense is outwards is left to the caller.
    """
    n_i, n_o = len(inner), len(outer)
    d = np.linalg.norm(xy[inner][:, None] - xy[outer][None], axis=-1)
    i0, j0 = np.unravel_index(np.argmin(d), d.shape)
    inner, outer = np.roll(inner, -i0), np.roll(outer, -j0)
    tris, i, j = [], 0, 0
    while i < n_i or j < n_o:
        a, b = inner[i % n_i], outer[j % n_o]
        if j == n_o or (i < n_i and np.linalg.norm(xy[inner[(i + 1) % n_i]] - xy[b])
                        <= np.linalg.norm(xy[outer[(j + 1) % n_o]] - xy[a])):
            tris.append((a, b, inner[(i + 1) % n_i]))
            i += 1
        else:
            tris.append((a, b, outer[(j + 1) % n_o]))
            j += 1
    return np.array(tris)


def zip_by_angle(inner: np.ndarray, outer: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """(T, 3) triangles filling the strip between two loops round one centre, walked by angle.

    Both loops must run counter-clockwise round the inner loop's centroid in the (x, y) plane.
    The walk advances on whichever loop's next vertex comes first by angle about that centre,
    so the two loops stay in step all the way round. The greedy shortest-edge rule of
    ``zip_loops`` does not: between an eye's outermost ring and the Poisson samples round it (a
    rim with a fifth more points, some pulled in towards the nose) it could run ahead on one
    loop and fan back, and a run of two dozen triangles came out wound backwards. The strip
    comes consistently oriented; which sense is outwards is left to the caller.
    """
    c = xy[inner].mean(axis=0)

    def unwrapped(loop):
        a = np.arctan2(xy[loop, 1] - c[1], xy[loop, 0] - c[0])
        start = int(np.argmin(np.mod(a, 2 * np.pi)))        # the first at or after angle 0
        loop = np.roll(loop, -start)
        a = np.unwrap(np.roll(a, -start))
        return loop, a - 2 * np.pi * np.floor(a[0] / (2 * np.pi))

    inner, ai = unwrapped(inner)
    outer, ao = unwrapped(outer)
    n_i, n_o = len(inner), len(outer)
    ai = np.r_[ai, ai[0] + 2 * np.pi]
    ao = np.r_[ao, ao[0] + 2 * np.pi]
    tris, i, j = [], 0, 0
    while i < n_i or j < n_o:
        a, b = inner[i % n_i], outer[j % n_o]
        if j == n_o or (i < n_i and ai[i + 1] <= ao[j + 1]):
            tris.append((a, b, inner[(i + 1) % n_i]))
            i += 1
        else:
            tris.append((a, b, outer[(j + 1) % n_o]))
            j += 1
    return np.array(tris)
