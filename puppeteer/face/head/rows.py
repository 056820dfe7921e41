"""Rows of vertices across the forehead, laid along the lines where the frontalis folds the skin.

Forehead wrinkles (paper 4) are a train of parabolic bumps about a centimetre apart. Poisson-disc
samples at the budget of the paper's 2,500-vertex face put two or three vertices on each bump at
random phases, and the wrinkles come out as a jagged, broken pattern. Rows instead sample every
wrinkle the same way: ``spacing`` is a quarter of a wrinkle period, so rows fall on the feet,
the slopes and the crests. The rows bend down towards the temples (``bend * x^2``) as the lines of
constant distance along the frontalis' pull do on the curved forehead, and they stop above the
brow ridge. Consecutive rows are staggered by half a step so the triangles between them are near
equilateral.

The rows follow configs/face/head.toml [forehead_rows]; the frontalis wrinkle trains of
configs/face/muscles.toml are placed so that their inner feet lie on rows (see the comment there).
"""

from __future__ import annotations

import numpy as np


def row_points(params: dict, brow_y) -> np.ndarray:
    """(n, 2) front-plane points of the rows on the subject's right half (x < 0)."""
    r = params["forehead_rows"]
    step, half = r["step"], r["half_width"]
    out = []
    for j in range(r["count"]):
        start = 0.5 if j % 2 == 0 else 1.0
        x = -(np.arange(start, half / step + 1.0, 1.0) * step)
        x = x[-x <= half]
        y = r["first"] + j * r["spacing"] - r["bend"] * x * x
        keep = y >= brow_y(-x) + r["brow_margin"]
        out.append(np.column_stack([x[keep], y[keep]]))
    return np.vstack(out)


def row_band(xy: np.ndarray, params: dict, brow_y, margin: np.ndarray) -> np.ndarray:
    """(n,) True for front-plane points within ``margin`` (n,) of the rows' band (a keep-out)."""
    r = params["forehead_rows"]
    x, y = xy[:, 0], xy[:, 1]
    straight = y + r["bend"] * x * x
    last = r["first"] + (r["count"] - 1) * r["spacing"]
    return ((straight >= r["first"] - margin) & (straight <= last + margin)
            & (np.abs(x) <= r["half_width"] + margin) & (y >= brow_y(np.abs(x)) + r["brow_margin"] - margin))
