"""Bring an imported mesh into the project's frame: cm, +y up, +z out, subject's right at -x.

Scale: the landmark file's ``[mesh] units`` or ``scale`` when given; otherwise the power of ten
that brings the face's size (the similarity fit of its landmarks to the default head's) closest
to the default head's. A power of ten, because meshes come in mm, cm or m and a rig should keep
the face's own proportions and size: a child's face stays smaller than the default head.

Orientation: ``[mesh] up`` and ``out`` when given; otherwise the rotation of the least-squares
similarity from the face's landmarks to the default head's (Umeyama), which finds any
orientation in closed form (no search, no local minimum) and keeps a face that is already in
the project's frame as it is but for its small tilt relative to the default head.

Placement: the landmarks' centroid is moved onto the default head's, so the cameras' presets
frame the face as they frame the default head.

A face whose landmarks come out mirrored (the left eye at -x) is a UserError: a mirrored mesh
or swapped right/left names, which no rotation fixes.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from puppeteer.errors import UserError
from puppeteer.face.anymesh.landmark_file import LandmarkFile, axis_vector
from puppeteer.face.anymesh.warp import Similarity


class Placement(NamedTuple):
    """mesh units -> project frame: p' = scale * rotation @ p + translation; how each was found."""

    scale: float
    rotation: np.ndarray
    translation: np.ndarray
    inferred_scale: bool
    inferred_axes: bool

    def __call__(self, points: np.ndarray) -> np.ndarray:
        return self.scale * np.asarray(points, np.float64) @ self.rotation.T + self.translation


def _stated_rotation(marks: LandmarkFile) -> np.ndarray:
    assert marks.up is not None and marks.out is not None      # the reader states both or neither
    up = axis_vector(marks.up, marks.source, "up")
    out = axis_vector(marks.out, marks.source, "out")
    return np.array([np.cross(up, out), up, out])


def place(points: dict[str, np.ndarray], marks: LandmarkFile, reference: dict[str, np.ndarray]) -> Placement:
    """The placement of a face whose landmarks (mesh units) are ``points``."""
    names = list(reference)
    src = np.array([points[n] for n in names])
    dst = np.array([reference[n] for n in names])
    spread = np.linalg.svd(src - src.mean(axis=0), compute_uv=False)
    if not spread[1] > 1e-9 * max(spread[0], 1e-300):
        raise UserError(f"{marks.source}: degenerate input: the landmarks lie on one line or point; "
                        "they must mark different places on the face")
    fit = Similarity.fit(src, dst)
    rotation = fit.rotation if marks.up is None else _stated_rotation(marks)
    if marks.scale is not None:
        scale = marks.scale
    else:
        scale = 10.0 ** round(math.log10(fit.scale))
    placed = scale * src @ rotation.T
    translation = dst.mean(axis=0) - placed.mean(axis=0)
    result = Placement(scale, rotation, translation, marks.scale is None, marks.up is None)
    p = {n: result(points[n]) for n in ("eye_right_outer", "eye_left_outer", "forehead_top", "chin", "nose_tip")}
    if not p["eye_left_outer"][0] > p["eye_right_outer"][0]:
        raise UserError(f"{marks.source}: the left eye comes out on the subject's right (-x): the mesh is "
                        "mirrored or the right/left landmark names are swapped")
    if not p["nose_tip"][2] > 0.5 * (p["eye_right_outer"][2] + p["eye_left_outer"][2]):
        raise UserError(f"{marks.source}: the nose comes out behind the eyes: the mesh is mirrored, the "
                        "right/left landmark names are swapped, or [mesh] out is wrong")
    if not p["forehead_top"][1] > p["chin"][1]:
        raise UserError(f"{marks.source}: the forehead comes out below the chin: check [mesh] up")
    check_fit(names, fit(src), dst, marks.source)
    return result


#: a landmark further than this fraction of the face's size from where the best similarity puts
#: it does not mark that place on this mesh (the MediaPipe face's worst, a cheek, is 0.09 off)
MAX_MISFIT = 0.2


def check_fit(names: list[str], fitted: np.ndarray, reference: np.ndarray, source: str) -> None:
    """UserError naming the landmarks that do not fit (worst first), before they make a contour
    cross itself or a muscle land off the face: typically a landmark file of another mesh."""
    span = float(np.ptp(reference, axis=0).max())
    off = np.linalg.norm(fitted - reference, axis=1) / span
    bad = [i for i in np.argsort(-off) if off[i] > MAX_MISFIT]
    if bad:
        worst = ", ".join(f"{names[i]} ({off[i] * span:.1f} cm off)" for i in bad[:4])
        more = f" and {len(bad) - 4} more" if len(bad) > 4 else ""
        raise UserError(f"{source}: landmarks that do not fit this face: {worst}{more} (more than "
                        f"{MAX_MISFIT:.0%} of the face's size from where the others put them); are the "
                        "indices of this mesh?")
