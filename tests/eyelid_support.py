"""Lid margins of the default head found independently of the eyelid stage, and gap measures.

The margins are the mesh's boundary vertices (edges of one triangle) in each eye's upper and
lower eyelid regions; on the default head every upper margin vertex has a lower partner at the
same x (the eye loops are built that way), except the two canthi shared by both lids.
"""

from __future__ import annotations

import numpy as np

from puppeteer.face.mesh import REGION_NUMBER

SIDES = ("right", "left")


def boundary(triangles: np.ndarray, n: int) -> np.ndarray:
    edges = np.sort(np.asarray(triangles, np.int64)[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    out = np.zeros(n, bool)
    out[unique[counts == 1].ravel()] = True
    return out


def margin_pairs(mesh, side: str) -> tuple[np.ndarray, np.ndarray]:
    """(upper, lower) vertex indices of the margin pairs of one eye (same x), canthi excluded."""
    edge = boundary(mesh.triangles, mesh.n_vertices)
    up = np.flatnonzero(edge & (mesh.region == REGION_NUMBER[f"{side}_upper_eyelid"]))
    lo = np.flatnonzero(edge & (mesh.region == REGION_NUMBER[f"{side}_lower_eyelid"]))
    x = mesh.vertices
    j = np.abs(x[up, 0][:, None] - x[lo, 0][None, :]).argmin(axis=1)
    same = np.abs(x[up, 0] - x[lo[j], 0]) < 1e-9
    assert same.sum() >= 8, "the default head's margins should pair up"
    return up[same], lo[j[same]]


def gap(vertices: np.ndarray, pairs) -> float:
    """Largest distance between paired upper and lower margin vertices."""
    up, lo = pairs
    return float(np.linalg.norm(vertices[up] - vertices[lo], axis=1).max())


def signed_opening(vertices: np.ndarray, pairs, centre: np.ndarray) -> np.ndarray:
    """Per pair, the upper margin's elevation about the eye centre minus the lower's (radians)."""
    up, lo = pairs
    def elevation(p):
        return np.arctan2(p[:, 1] - centre[1], p[:, 2] - centre[2])
    return elevation(vertices[up]) - elevation(vertices[lo])
