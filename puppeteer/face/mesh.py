"""The indexed face mesh and its eleven regions (paper 2.1).

Vertices are stored once and triangles hold indices into them. Vertices are ordered by region,
so that "is vertex i in region R" is one range check against ``region_ranges`` (the paper's
description file). Sub-regions (lips, eyebrows) are masks inside their regions.

Coordinates are centimetres, +y up, +z out of the face, the subject's right side at -x (the
MediaPipe convention, so imported meshes need no flip). Triangles wind counter-clockwise seen
from outside.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

# Region numbers as in the paper: 1-5 the subject's right side, 6-10 the left, 11 the rest.
REGIONS: dict[int, str] = {
    1: "right_lower_face",
    2: "right_middle_face",
    3: "right_lower_eyelid",
    4: "right_upper_eyelid",
    5: "right_upper_face",
    6: "left_lower_face",
    7: "left_middle_face",
    8: "left_lower_eyelid",
    9: "left_upper_eyelid",
    10: "left_upper_face",
    11: "rest_of_head",
}
REGION_NUMBER: dict[str, int] = {name: n for n, name in REGIONS.items()}
SUBREGIONS = ("lower_lip", "upper_lip", "eyebrows")
NO_BROW = 4.0   # a brow coordinate this large is plain skin


def plain_tint(n: int) -> np.ndarray:
    """(n, 3) tint of a mesh with neither lips nor brows marked."""
    tint = np.zeros((n, 3), dtype=np.float32)
    tint[:, 1:] = NO_BROW
    return tint


@dataclass(frozen=True)
class FaceMesh:
    """A face mesh ordered by region.

    Attributes:
        vertices: (N, 3) float64 rest positions in cm.
        triangles: (M, 3) int32 vertex indices, counter-clockwise from outside.
        region: (N,) int8 region number 1..11 of each vertex, non-decreasing.
        subregions: name -> (N,) bool mask, for "lower_lip", "upper_lip", "eyebrows".
        tint: (N, 3) float32 for the skin shader: lip weight in 0..1, and the two brow
            coordinates (across, beyond the ends; a pixel is brow where their length is < 1,
            see head/regions.py brow_tint). ``plain_tint(n)`` is skin everywhere.
        landmarks: name -> (3,) float64 named points (eye centres, mouth corners, ...).
        lod: level of detail this mesh was built at (0 is the paper's density).
        outline: how the mesh is drawn with a smooth outline (``face/outline.py``
            ``OutlineRefinement.arrays``); empty: drawn as it is.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    region: np.ndarray
    subregions: dict[str, np.ndarray]
    tint: np.ndarray
    landmarks: dict[str, np.ndarray] = field(default_factory=dict)
    lod: int = 0
    outline: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def n_vertices(self) -> int:
        return len(self.vertices)

    @property
    def n_triangles(self) -> int:
        return len(self.triangles)

    @property
    def region_ranges(self) -> dict[str, tuple[int, int]]:
        """Region name -> (first, last) vertex index, inclusive, as in the paper's file."""
        out = {}
        for number, name in REGIONS.items():
            idx = np.flatnonzero(self.region == number)
            if len(idx):
                out[name] = (int(idx[0]), int(idx[-1]))
        return out

    def description(self) -> str:
        """The paper's description file: one line per region with its first and last vertex."""
        lines = []
        for name, (first, last) in self.region_ranges.items():
            label = name.replace("_", " ").capitalize()
            lines.append(f"{label} start vertex {first} {label} end vertex {last}")
        return "\n".join(lines) + "\n"
