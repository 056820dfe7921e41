"""Shared data for the any-mesh tests: the MediaPipe canonical face (examples/faces, Apache-2.0, see
its NOTICE.md) rigged once per session, and helpers on its landmarks."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "examples" / "faces"
MP_OBJ = DATA / "mediapipe_canonical_face.obj"
MP_LANDMARKS = DATA / "mediapipe_canonical_face.landmarks.toml"


@cache
def mediapipe_face():
    """The rigged canonical face (RiggedFace) and its FaceRig."""
    from puppeteer.face.anymesh.fit import rig_face
    from puppeteer.face.anymesh.landmark_file import load_landmarks
    from puppeteer.face.anymesh.obj import load_obj
    from puppeteer.face.rig import FaceRig
    from puppeteer.face.stages import default_stages
    obj = load_obj(MP_OBJ)
    face = rig_face(obj.vertices, obj.triangles, load_landmarks(MP_LANDMARKS), str(MP_OBJ))
    return face, FaceRig(face.mesh, face.muscles, default_stages(face.mesh))


def landmark_vertex(face, name: str) -> int:
    """The rigged vertex of a landmark of the MediaPipe file."""
    from puppeteer.face.anymesh.landmark_file import load_landmarks
    index = load_landmarks(MP_LANDMARKS).indices[name]
    return int(np.flatnonzero(face.original == index)[0])


def face_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    p = vertices[triangles]
    return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
