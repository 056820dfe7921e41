"""Place the vertices of the head: Poisson-disc samples with a spacing that varies over the head.

Spacing is what sets the mesh density: fine around the eyes, nose and mouth, a little coarser on
the forehead and cheeks, coarse on the sides and back of the head, as the paper asks (2.1).
Between the brows, where the corrugator folds the skin (paper 4), the spacing is finer again
(``density.wrinkles``); the forehead above the brows, where the frontalis folds it, gets rows of
vertices instead (rows.py). The
samples are drawn on the subject's right half only and mirrored, so the mesh is exactly
symmetric (vertex i on the right has a mirror vertex on the left), which the symmetry tests and
any left/right comparison of muscles rely on. No vertex lies on the midline itself.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from puppeteer.face.head.ears import ear_coordinates, outline


def fibonacci_sphere(n: int) -> np.ndarray:
    """(n, 3) nearly uniform unit directions (a Fibonacci lattice): deterministic, no RNG."""
    i = np.arange(n) + 0.5
    phi = np.arccos(1 - 2 * i / n)
    theta = np.pi * (1 + 5 ** 0.5) * i
    return np.stack([np.cos(theta) * np.sin(phi), np.cos(phi), np.sin(theta) * np.sin(phi)], axis=1)


def _smooth(t):
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3 - 2 * t)


def spacing(points: np.ndarray, params: dict) -> np.ndarray:
    """Target vertex spacing (cm) at surface points (n, 3) of the head."""
    d = params["density"]
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    ax = np.abs(x)
    front = _smooth((z + 1.5) / 3.0) * _smooth((10.8 - y) / 1.5) * _smooth((y + 11.5) / 1.5)
    back = _smooth((-z - 4.0) / 4.0)
    s = d["sides"] * (1 - back) + d["back"] * back
    s = s * (1 - front) + d["face"] * front
    # the cranium above and behind the face: fine enough that its outline shows no polygon edges
    # (issue 19), while the face's own regions at the sides keep their density (and their cost)
    cranium = np.maximum(_smooth((y - 8.5) / 1.5), _smooth((-z - 2.0) / 1.5)) * (1 - front)
    s = s * (1 - cranium) + d["cranium"] * cranium
    neck = _smooth((-y - 12.0) / 3.0)
    s = s * (1 - neck) + d["back"] * neck
    # forehead
    fh = front * _smooth((y - 4.0) / 1.0)
    s = s * (1 - fh) + d["forehead"] * fh
    # the glabella, where the corrugator raises vertical wrinkles between the brows, and the top
    # of the nose bridge, where the procerus creases it (AU4, AU9)
    glabella = front * _smooth((y - 2.5) / 0.4) * _smooth((5.6 - y) / 0.4) * _smooth((2.0 - ax) / 0.5)
    s = s * (1 - glabella) + d["wrinkles"] * glabella
    # features: eyes, nose, mouth
    e = params["eyes"]
    ex, ey = e["centre"][0], e["centre"][1]
    w_eye = _smooth((2.6 - np.sqrt(((ax - ex) / 1.25) ** 2 + ((y - ey - 0.2) / 1.0) ** 2)) / 1.0)
    w_nose = _smooth((1.9 - ax) / 0.6) * _smooth((y + 2.2) / 0.6) * _smooth((3.2 - y) / 0.8)
    m = params["mouth"]
    w_mouth = _smooth((2.4 - np.sqrt((ax / (m["half_width"] + 0.6)) ** 2 + ((y - m["centre_y"]) / 1.0) ** 2) * 1.6) / 0.8)
    w = np.maximum.reduce([w_eye, w_nose, w_mouth]) * front
    s = s * (1 - w) + d["features"] * w
    # ears: fine enough for the rim and the bowl to show (ears.py)
    er = params["ears"]
    _, u, v = ear_coordinates(points, er)
    w_ear = _smooth((1.0 - outline(u, v, er)) / 0.7) * _smooth((ax - 5.8) / 0.6)
    s = s * (1 - w_ear) + d["ears"] * w_ear
    return s


def poisson_half(points: np.ndarray, dirs: np.ndarray, radius: np.ndarray,
                 keep_out: np.ndarray, seed: int = 20030101) -> np.ndarray:
    """Greedy Poisson-disc selection among candidate surface points on the right half (x < 0).

    A candidate is taken unless an earlier taken point, or the mirror image of one, lies closer
    than the candidate's spacing. Candidates in ``keep_out`` (feature loops own that area) and
    within half a spacing of the midline are never taken. Order is fixed (by candidate index
    through a permutation seeded by ``seed``), so the result is deterministic.
    """
    rng = np.random.default_rng(seed)
    order = rng.permutation(len(points))
    tree = cKDTree(points)
    alive = ~keep_out & (points[:, 0] < -0.5 * radius)
    taken = []
    mirror = points * np.array([-1.0, 1.0, 1.0])
    for i in order:
        if not alive[i]:
            continue
        taken.append(i)
        r = 0.9 * radius[i]
        for j in tree.query_ball_point(points[i], r):
            alive[j] = False
        for j in tree.query_ball_point(mirror[i], r):
            alive[j] = False
    return np.array(sorted(taken), dtype=int)
