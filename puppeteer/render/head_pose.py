"""The head pose controls turn the view: the camera orbits the other way round the head.

``head_yaw`` and ``head_pitch`` (-1..1 = -45..45 degrees, as OpenFace's pose is imported) are
face controls like any other, but the rig does not move the skull; the renderer turns the
camera instead, so a take (or a controller) that turns the head turns the face on screen while
the rig stays the rig. ``head_roll`` is kept in the state and not drawn. The live loop, playback
and export all draw through this one function, so the same state gives the same picture.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from puppeteer.render.camera import MAX_ELEVATION

HEAD_RANGE = 45.0   # degrees at head_yaw / head_pitch = 1


def head_camera(base, yaw: float, pitch: float):
    """``base`` (a Camera) orbited against a head turned by ``yaw`` and ``pitch`` (-1..1);
    ``base`` itself when the head is straight."""
    if not yaw and not pitch:
        return base
    elevation = float(np.clip(base.elevation - pitch * HEAD_RANGE, -MAX_ELEVATION, MAX_ELEVATION))
    return replace(base, azimuth=base.azimuth - yaw * HEAD_RANGE, elevation=elevation)


def head_levels(state) -> tuple[float, float]:
    """(head_yaw, head_pitch) of a FaceState (0 for a space without them)."""
    index = state.space.index
    yaw = float(state.levels[index["head_yaw"]]) if "head_yaw" in index else 0.0
    pitch = float(state.levels[index["head_pitch"]]) if "head_pitch" in index else 0.0
    return yaw, pitch
