"""The default head's own landmarks: the points every other face is warped from.

Positions, derived in code from the default head (its landmark points come from its loops and
shape parameters, ``puppeteer.face.head.build.landmarks``), so they follow the head whenever
head.toml changes; ``landmark_text`` writes them as a landmark file (positions instead of
indices), which is what lets the default head itself be rigged through the landmark path.

One name means something else on the default head: its ``cheek_*`` points are where the
complexion puts the cheeks' colour, while the vocabulary's ``cheek_*`` (MediaPipe's 234 and 454)
is the face's outline at cheekbone level. The reference for the warp is therefore the default
head's widest vertex between the nose and the eyes, in front of the ear (``outline_cheek``).
"""

from __future__ import annotations

import numpy as np

from puppeteer.face.anymesh.landmark_file import vocabulary
from puppeteer.face.mesh import FaceMesh

#: the band of height (cm, relative to the nose tip .. the eye corners) the outline cheek is in
CHEEK_BAND = (0.0, 1.0)
#: how far behind the face the outline may be (cm below the eye centres' z, the ear is further)
CHEEK_DEPTH = 7.0


def outline_cheek(mesh: FaceMesh, side: str) -> np.ndarray:
    """(3,) the head's widest vertex on ``side`` between nose-tip and eye-corner height."""
    v = mesh.vertices
    lm = mesh.landmarks
    low, high = lm["nose_tip"][1], lm[f"eye_{side}_outer"][1]
    y0 = low + CHEEK_BAND[0] * (high - low)
    y1 = low + CHEEK_BAND[1] * (high - low)
    sel = (v[:, 1] >= y0) & (v[:, 1] <= y1) & (v[:, 2] > lm[f"eye_{side}_center"][2] - CHEEK_DEPTH)
    x = v[sel, 0] * (-1.0 if side == "right" else 1.0)
    return v[np.flatnonzero(sel)[np.argmax(x)]].copy()


def reference_landmarks(mesh: FaceMesh) -> dict[str, np.ndarray]:
    """Name -> (3,) position of every vocabulary landmark on the default head ``mesh``."""
    out = {}
    for name in vocabulary():
        if name.startswith("cheek_"):
            out[name] = outline_cheek(mesh, name.split("_")[1])
        else:
            out[name] = np.asarray(mesh.landmarks[name], dtype=np.float64).copy()
    return out


def landmark_text(marks: dict[str, np.ndarray]) -> str:
    """A landmark file of positions (cm, the project's axes), e.g. the default head's."""
    lines = ["# Landmarks as positions (cm, +y up, +z out of the face, subject's right at -x).", "[landmarks]"]
    lines += [f"{name} = [{p[0]:.17g}, {p[1]:.17g}, {p[2]:.17g}]" for name, p in marks.items()]
    lines += ["", "[mesh]", 'units = "cm"', 'up = "+y"', 'out = "+z"']
    return "\n".join(lines) + "\n"
