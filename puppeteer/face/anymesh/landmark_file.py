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

import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from puppeteer import resources
from puppeteer.errors import UserError, unknown_name
from puppeteer.face.anymesh.obj import read_text

UNITS = {"mm": 0.1, "cm": 1.0, "m": 100.0, "in": 2.54}
AXES = ("+x", "-x", "+y", "-y", "+z", "-z")


@cache
def vocabulary() -> dict[str, str]:
    """Landmark name -> what it marks, in the order of configs/face/landmarks.toml."""
    with resources.config_path("face", "landmarks.toml").open("rb") as fh:
        return dict(tomllib.load(fh)["landmarks"])


@dataclass(frozen=True)
class LandmarkFile:
    """Landmarks by name, and the stated scale (cm per unit) and axes, if any.

    A landmark is a vertex index (int) or a position (three floats, mesh units): positions let
    a landmark sit between vertices (the default head's landmark file is positions).
    """

    indices: dict[str, int | tuple[float, float, float]]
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


def _mesh_table(table: object, source: str) -> tuple[float | None, str | None, str | None]:
    if not isinstance(table, dict):
        raise UserError(f"{source}: [mesh] must be a table with units/scale, up and out")
    for key in table:
        if key not in ("units", "scale", "up", "out"):
            raise unknown_name(f"key in [mesh] of {source}", key, ("units", "scale", "up", "out"))
    scale = None
    if "units" in table:
        if table["units"] not in UNITS:
            raise UserError(f"{source}: [mesh] units = {table['units']!r}; valid: {', '.join(UNITS)}")
        scale = UNITS[table["units"]]
    if "scale" in table:
        s = table["scale"]
        if isinstance(s, bool) or not isinstance(s, (int, float)) or not s > 0 or s == float("inf"):
            raise UserError(f"{source}: [mesh] scale = {s!r} must be a positive number (cm per mesh unit)")
        scale = float(s)
    up, out = table.get("up"), table.get("out")
    if (up is None) != (out is None):
        raise UserError(f"{source}: [mesh] needs both up and out (or neither, to infer them)")
    if up is not None:
        u, o = axis_vector(up, source, "up"), axis_vector(out, source, "out")
        if abs(float(u @ o)) > 0.5:
            raise UserError(f"{source}: [mesh] up = {up!r} and out = {out!r} must be different axes")
    return scale, up, out


def parse_landmarks(text: str, source: str = "<landmarks>") -> LandmarkFile:
    """Parse landmark TOML text (indices not yet checked against a mesh: see ``check_range``)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{source}: not valid TOML: {exc}") from None
    table = data.get("landmarks")
    names = vocabulary()
    if not isinstance(table, dict):
        raise UserError(f"{source}: no [landmarks] table; it needs name = vertex index for: {', '.join(names)}")
    for key in data:
        if key not in ("landmarks", "mesh"):
            raise unknown_name(f"table in {source}", key, ("landmarks", "mesh"))
    for name in table:
        if name not in names:
            raise unknown_name(f"landmark in {source}", name, names)
    missing = [n for n in names if n not in table]
    if missing:
        raise UserError(f"{source}: missing landmark{'s' if len(missing) > 1 else ''} {', '.join(missing)}; "
                        f"every one of these is needed: {', '.join(names)}")
    indices = {}
    for name in names:
        value = table[name]
        if isinstance(value, list) and len(value) == 3 and all(
                isinstance(c, (int, float)) and not isinstance(c, bool) and abs(c) < float("inf") for c in value):
            indices[name] = tuple(float(c) for c in value)
            continue
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise UserError(f"{source}: landmark {name} = {value!r} must be a vertex index (a whole number "
                            ">= 0) or a position [x, y, z]")
        indices[name] = value
    scale, up, out = _mesh_table(data.get("mesh", {}), source)
    return LandmarkFile(indices, scale, up, out, source)


def load_landmarks(path: Path | str) -> LandmarkFile:
    text = read_text(path, "landmark file")
    if not text.strip():
        raise UserError(f"{path}: empty file, expected a landmark TOML with a [landmarks] table")
    return parse_landmarks(text, str(path))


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
