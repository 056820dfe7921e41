"""Shared helpers for the mouth tests: the default rig's mouth stage and posed control points."""

from __future__ import annotations

import numpy as np

from puppeteer.face.mouth import MouthStage
from puppeteer.face.rig import FaceRig

#: controls that move the lips (vector muscles round the mouth and the mouth's own two)
MOUTH_CONTROLS = ("zygomatic_major_right", "zygomatic_major_left", "risorius_left",
                  "depressor_anguli_oris_right", "levator_labii_superioris_left",
                  "depressor_labii_inferioris_right", "mentalis", "buccinator_left",
                  "orbicularis_oris", "jaw_open")


def mouth_of(rig: FaceRig) -> MouthStage:
    return next(s for s in rig.stages if isinstance(s, MouthStage))


def posed(rig: FaceRig, levels: dict) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, lip control points) of a solve."""
    points = rig.solve_points(levels)
    mouth = mouth_of(rig)
    return points[:rig.mesh.n_vertices], points[mouth.controls]


def angle_about(axis_point: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Angle of points about an x-parallel axis through ``axis_point`` (positive opens the jaw)."""
    return np.arctan2(points[:, 2] - axis_point[2], points[:, 1] - axis_point[1])
