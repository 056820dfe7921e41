"""Regions, sub-regions and tints of an imported face, carried over from the warped default head.

The paper's regions are drawn by hand on one mesh; the default head has them from rules
(puppeteer/face/head/regions.py). A new face gets them by warping the default head onto it (the
thin-plate spline through the landmarks) and giving each vertex the region, sub-region flags and
tint (lip red, brow coordinates) of the nearest warped default-head vertex. So the regions are
defined relative to the landmarks, and the default head mapped onto itself keeps its own.

Two corrections follow (for meshes whose openings were cut), because a nearest-vertex copy knows
nothing of the new mesh's connectivity:
- cut openings: the margins traced along the landmark contours go into the lids and lips (the
  upper eyelid / lower eyelid regions; the upper lip in the middle face, the lower lip with the
  corners in the lower face, which the jaw carries), so the lid and lip models find them;
- islands: a connected piece of a region smaller than that region's largest piece joins the
  region most of its neighbours are in, so every region is one piece of skin.
Then the vertices are reordered by region (paper 2.1), keeping the file's order inside a region
(a stable sort: the default head, already ordered, keeps its numbering).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from puppeteer.face.anymesh.openings import Opening
from puppeteer.face.eyelids.geometry import adjacency
from puppeteer.face.mesh import REGION_NUMBER, SUBREGIONS, FaceMesh

#: |x| under which a vertex is on the midline, as a fraction of the mesh's largest extent;
#: midline vertices go to the subject's right, whatever the rounding of their x (the default head
#: has no midline vertices to copy from). Scaled to the mesh because an OBJ keeps only so many
#: digits: written with six significant digits and placed (turned, moved), the canonical face's
#: midline lands up to ~1e-5 of its size off zero, and a fixed 1e-7 cm put 24 of its midline
#: vertices on the wrong side (the two sides' faces then differed by up to 0.44 cm).
MIDLINE = 1e-4


def midline_tolerance(vertices: np.ndarray) -> float:
    """|x| (cm) under which a vertex of this mesh counts as on the midline."""
    span = float(np.ptp(vertices, axis=0).max()) if len(vertices) else 0.0
    return max(MIDLINE * span, 1e-9)


def _side(x: np.ndarray, base: str, tolerance: float) -> np.ndarray:
    return np.where(x < tolerance, REGION_NUMBER[f"right_{base}"], REGION_NUMBER[f"left_{base}"])


def nearest(reference: FaceMesh, warped: np.ndarray, vertices: np.ndarray):
    """Region, sub-region masks and tint of each vertex from its nearest warped reference vertex."""
    query = np.array(vertices, dtype=np.float64)
    tolerance = midline_tolerance(query)
    query[np.abs(query[:, 0]) < tolerance, 0] = -tolerance   # the right one of two mirror neighbours
    _, j = cKDTree(warped).query(query)
    region = np.asarray(reference.region, dtype=np.int64)[j]
    sub = {name: np.asarray(reference.subregions[name])[j].copy() for name in SUBREGIONS}
    return region, sub, np.asarray(reference.tint, dtype=np.float32)[j].copy()


def force_margins(vertices: np.ndarray, region: np.ndarray, sub: dict, tint: np.ndarray,
                  openings: list[Opening]) -> None:
    """Put the margins of cut openings in their lids and lips (in place)."""
    x = vertices[:, 0]
    tolerance = midline_tolerance(vertices)
    for o in openings:
        if not o.cut:
            continue
        upper, lower = o.upper, o.lower[1:-1]
        if o.name.startswith("eye_"):
            side = o.name.split("_")[1]
            region[upper] = REGION_NUMBER[f"{side}_upper_eyelid"]
            region[lower] = REGION_NUMBER[f"{side}_lower_eyelid"]
        else:
            top, bottom = upper[1:-1], np.r_[lower, upper[[0, -1]]]
            region[top] = _side(x[top], "middle_face", tolerance)
            region[bottom] = _side(x[bottom], "lower_face", tolerance)
            sub["upper_lip"][top], sub["lower_lip"][top] = True, False
            sub["lower_lip"][bottom], sub["upper_lip"][bottom] = True, False
            tint[np.r_[top, bottom], 0] = np.maximum(tint[np.r_[top, bottom], 0], 1.0)


def merge_islands(region: np.ndarray, adj: sp.csr_matrix, rounds: int = 8) -> None:
    """Every region one connected piece: smaller pieces join their neighbours' commonest region."""
    coo = adj.tocoo()
    for _ in range(rounds):
        same = region[coo.row] == region[coo.col]
        graph = sp.coo_matrix((np.ones(int(same.sum())), (coo.row[same], coo.col[same])), shape=adj.shape)
        _, piece = connected_components(graph, directed=False)
        changed = False
        for r in np.unique(region):
            pieces = np.unique(piece[region == r])
            if len(pieces) < 2:
                continue
            sizes = np.array([(piece == p).sum() for p in pieces])
            for p in pieces[sizes < sizes.max()]:
                members = np.flatnonzero(piece == p)
                around = region[adj[members].indices]
                around = around[around != r]
                if len(around):
                    region[members] = np.bincount(around).argmax()
                    changed = True
        if not changed:
            return


def regions_of(reference: FaceMesh, warped: np.ndarray, vertices: np.ndarray, triangles: np.ndarray,
               openings: list[Opening]):
    """Region numbers, sub-region masks and tint of every vertex of the new face."""
    region, sub, tint = nearest(reference, warped, vertices)
    force_margins(vertices, region, sub, tint, openings)
    if any(o.cut for o in openings):
        merge_islands(region, adjacency(triangles, len(vertices)))
        force_margins(vertices, region, sub, tint, openings)
    return region, sub, tint


def region_order(region: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(order, rank): the vertices sorted by region (stable) and each old vertex's new index."""
    order = np.argsort(region, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return order, rank
