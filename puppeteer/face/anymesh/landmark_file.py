"""The landmark file of a mesh to rig: named vertex indices, and optionally its units and axes.

Format (TOML)::

    [landmarks]            # every name of configs/face/landmarks.toml: a 0-based vertex index
    nose_tip = 4           # or a position in mesh units, nose_tip = [0.0, -0.46, 7.59]
    ...
    [mesh]                 # optional; inferred from the landmarks when absent (orient.py)
    units = "mm"           # or scale = 0.1 (cm per mesh unit)
    up = "+y"              # the mesh axis that points up
    out = "+z"             # the mesh axis that points out of the face

Mistakes are one-line UserErrors: a missing name (all missing ones named, with the valid
names), an unknown name (with a did-you-mean), an index that is not a whole number or is out of
range for the mesh, a bad unit or axis.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from puppeteer import configfile, resources
from puppeteer.errors import UserError

UNITS = {"mm": 0.1, "cm": 1.0, "m": 100.0, "in": 2.54}
MESH_KEYS = ("units", "scale", "up", "out")
EMPTY_HINT = "expected a landmark TOML with a [landmarks] table"
AXES = ("+x", "-x", "+y", "-y", "+z", "-z")


@cache
def vocabulary() -> dict[str, str]:
    """Landmark name -> what it marks, in the order of configs/face/landmarks.toml."""
    top = configfile.read(resources.config_path("face", "landmarks.toml"), "landmark vocabulary").root
    top.check_keys(("landmarks",), required=("landmarks",), kind="table")
    table = top.table("landmarks")
    return {name: table.string(name) for name in table}


@dataclass(frozen=True)
class LandmarkFile:
    """Landmarks by name, and the stated scale (cm per unit) and axes, if any.

    A landmark is a vertex index (int) or a position (three floats, mesh units): positions let
    a landmark sit between vertices (the default head's landmark file is positions).
    """

    indices: dict[str, int | tuple[float, ...]]     # positions: three floats (the reader checks)
    scale: float | None = None
    up: str | None = None
    out: str | None = None
    source: str = "<landmarks>"


def axis_vector(text: str, source: str, key: str) -> np.ndarray:
    if text not in AXES:
        raise UserError(f"{source}: [mesh] {key} = {text!r} is not an axis; valid: {', '.join(AXES)}")
    v = np.zeros(3)
    v["xyz".index(text[1])] = 1.0 if text[0] == "+" else -1.0
    return v


def _mesh_table(table: configfile.Table) -> tuple[float | None, str | None, str | None]:
    table.check_keys(MESH_KEYS)
    scale = None
    if "units" in table:
        scale = UNITS[table.string("units", choices=UNITS, kind="unit")]
    if "scale" in table:
        scale = table.number("scale", above=0.0)
    up, out = table.string("up", None), table.string("out", None)
    if (up is None) != (out is None):
        raise table.error(None, "[mesh] needs both up and out (or neither, to infer them)")
    if up is not None:
        where = str(table.doc.path)
        try:
            u, o = axis_vector(up, where, "up"), axis_vector(out, where, "out")
        except UserError as exc:
            raise table.error("up" if up not in AXES else "out", str(exc).removeprefix(f"{where}: ")) from None
        if abs(float(u @ o)) > 0.5:
            raise table.error("out", f"[mesh] up = {up!r} and out = {out!r} must be different axes")
    return scale, up, out


def parse_landmarks(text: str, source: str = "<landmarks>") -> LandmarkFile:
    """Parse landmark TOML text (indices not yet checked against a mesh: see ``check_range``)."""
    return _parse(configfile.parse(text, source, "landmark file", EMPTY_HINT))


def _parse(doc: configfile.Document) -> LandmarkFile:
    names = vocabulary()
    if not isinstance(doc.data.get("landmarks"), dict):
        raise doc.error((), f"no [landmarks] table; it needs name = vertex index for: {', '.join(names)}")
    top = doc.root
    top.check_keys(("landmarks", "mesh"), kind="table")
    table = top.table("landmarks")
    table.check_keys(names, kind="landmark")
    missing = [n for n in names if n not in table]
    if missing:
        raise table.error(None, f"missing landmark{'s' if len(missing) > 1 else ''} {', '.join(missing)}; "
                                f"every one of these is needed: {', '.join(names)}")
    indices: dict[str, int | tuple[float, ...]] = {}
    for name in names:
        value = table.raw(name)
        if isinstance(value, list):
            indices[name] = table.numbers(name, 3)
            continue
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise table.error(name, f"landmark {name} = {value!r} must be a vertex index (a whole number "
                                    ">= 0) or a position [x, y, z]")
        indices[name] = value
    scale, up, out = _mesh_table(top.table("mesh", {}))
    return LandmarkFile(indices, scale, up, out, str(doc.path))


def load_landmarks(path: Path | str) -> LandmarkFile:
    return _parse(configfile.read(path, "landmark file", EMPTY_HINT))


def check_range(marks: LandmarkFile, n_vertices: int) -> None:
    """UserError naming the first landmark whose index is not a vertex of the mesh."""
    for name, i in marks.indices.items():
        if isinstance(i, int) and i >= n_vertices:
            raise UserError(f"{marks.source}: landmark {name} = {i} is out of range; the mesh has "
                            f"{n_vertices} vertices (valid: 0..{n_vertices - 1}, 0-based)")
    seen: dict[int, str] = {}
    for name, i in marks.indices.items():
        if not isinstance(i, int):
            continue
        if i in seen:
            raise UserError(f"{marks.source}: landmarks {seen[i]} and {name} are the same vertex {i}; "
                            "each landmark needs its own vertex")
        seen[i] = name
