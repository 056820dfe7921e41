"""A small Wavefront OBJ reader for face meshes: positions and faces, nothing else.

Only ``v`` and ``f`` lines matter to a rig; ``vt``, ``vn``, groups, materials, smoothing groups
and comments are skipped. Faces may use every index form (``1``, ``1/2``, ``1//3``, ``1/2/3``)
and negative (relative) indices; polygons with more than three corners are fan-triangulated
from their first corner (faces of a face mesh are small and convex enough for that). trimesh
would do the same but brings a dependency and merges or drops vertices on its own, while the rig
needs the file's own vertex numbering (the landmark file refers to it).

Every way a file can be unusable is one UserError line naming the file and, where there is
one, the line number: unreadable, binary, empty, malformed numbers, indices out of range.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from puppeteer.errors import UserError


class ObjMesh(NamedTuple):
    """(N, 3) float64 positions in file order and (M, 3) int64 0-based triangle indices."""

    vertices: np.ndarray
    triangles: np.ndarray


def read_text(path: Path | str, kind: str = "OBJ mesh") -> str:
    """The file as text; UserError for a missing, unreadable or binary file."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise UserError(f"{path}: {kind} not found") from None
    except IsADirectoryError:
        raise UserError(f"{path}: is a directory, expected an {kind} file") from None
    except OSError as exc:
        raise UserError(f"{path}: cannot read {kind}: {exc.strerror or exc}") from None
    if b"\0" in data[:65536]:
        raise UserError(f"{path}: is a binary file, expected a text {kind}")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        try:
            return data.decode("latin-1")
        except UnicodeDecodeError:    # pragma: no cover - latin-1 decodes every byte
            raise UserError(f"{path}: is not a text {kind}") from None


def _index(token: str, count: int, where: str) -> int:
    head = token.split("/", 1)[0]
    try:
        i = int(head)
    except ValueError:
        raise UserError(f"{where}: bad vertex index {token!r}; expected an integer like 12, 12/3 or 12//5") from None
    if i == 0 or i > count or -i > count:
        raise UserError(f"{where}: vertex index {i} out of range; the file has {count} vertices "
                        f"before this line (valid: 1..{count} or -1..-{count})")
    return i - 1 if i > 0 else count + i


#: |coordinate| beyond which a vertex is refused: a face is at most a few thousand units across in
#: any unit (mm, cm, m), and squared distances of 1e308 overflow to infinity in the fit
MAX_COORDINATE = 1e6


def parse_obj(text: str, source: str = "<obj>") -> ObjMesh:
    """Parse OBJ text (see the module docstring); UserError for anything a rig cannot use."""
    vertices: list[tuple[float, float, float]] = []
    triangles: list[tuple[int, int, int]] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        where = f"{source}:{number}"
        if parts[0] == "v":
            try:
                xyz = tuple(float(p) for p in parts[1:4])
            except ValueError:
                raise UserError(f"{where}: bad vertex {line!r}; expected 'v x y z' with numbers") from None
            if len(xyz) != 3 or not all(math.isfinite(c) for c in xyz):
                raise UserError(f"{where}: bad vertex {line!r}; expected 'v x y z' with finite numbers")
            if max(abs(c) for c in xyz) > MAX_COORDINATE:
                raise UserError(f"{where}: vertex {line!r} lies beyond {MAX_COORDINATE:g} units from the "
                                "origin (the limit: a face mesh in any unit fits well inside it)")
            vertices.append(xyz)
        elif parts[0] == "f":
            corners = [_index(t, len(vertices), where) for t in parts[1:]]
            if len(corners) < 3:
                raise UserError(f"{where}: face with {len(corners)} corners; a face needs at least 3")
            triangles.extend((corners[0], corners[i], corners[i + 1]) for i in range(1, len(corners) - 1))
    if not vertices:
        raise UserError(f"{source}: no vertices ('v' lines); is this an OBJ mesh?")
    if not triangles:
        raise UserError(f"{source}: no faces ('f' lines); a rig needs a surface, not a point cloud")
    return ObjMesh(np.array(vertices, dtype=np.float64), np.array(triangles, dtype=np.int64))


def load_obj(path: Path | str) -> ObjMesh:
    """Read an OBJ file (UserError for a missing, binary, empty or malformed one)."""
    text = read_text(path)
    if not text.strip():
        raise UserError(f"{path}: empty file, expected an OBJ mesh")
    return parse_obj(text, str(path))


def write_obj(path: Path, vertices: np.ndarray, triangles: np.ndarray, header: str = "") -> None:
    """Positions and triangles as OBJ text (1-based, full float precision)."""
    lines = [f"# {h}" for h in header.splitlines()]
    lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in np.asarray(vertices, dtype=np.float64)]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in np.asarray(triangles, dtype=np.int64)]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
