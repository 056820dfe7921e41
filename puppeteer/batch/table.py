"""The metadata table: one row per image, as Parquet (pyarrow) with a CSV copy beside it.

Columns, in this order:

- ``id``, ``file`` (relative to the output folder), and for clips ``frame`` and ``ramp``;
- every factor and setting by its own name (``view``, ``size``, ``au:AU12``, ``expression``...);
- ``level.<control>``: the level of each of the rig's controls exactly as the solver got it
  (after the expression and action-unit layer resolved the item's targets);
- ``lm.<landmark>.x``, ``lm.<landmark>.y`` (pixels, top-left origin, y down) and
  ``lm.<landmark>.visible`` for every named landmark (``landmarks.py``);
- for a face rigged from the MediaPipe canonical mesh, ``mp.<k>.x``, ``mp.<k>.y``,
  ``mp.<k>.visible`` for its 468 points (k = 0..467, MediaPipe's numbering);
- ``arkit_<shape>`` for ARKit's 52 blendshapes (``arkit_eyeBlinkLeft`` ... ``arkit_tongueOut``,
  Apple's names and order, ``face/arkit.py``): the weight in 0..1 that the live bridge, the
  glTF morph targets and the Live Link Face CSV give the same face state, so a detector trained
  on the set can be scored against what those tools read.

``COLUMN_GROUPS`` is the one list of what a row holds besides the item itself: a new group of
columns is one more function there.
pyarrow is the maintained reference implementation of Parquet and writes the CSV as well, with
the same column types.
"""

from __future__ import annotations

import io
from pathlib import Path

from puppeteer.batch.design import Item
from puppeteer.batch.store import write_atomic

ARKIT_PREFIX = "arkit_"         # arkit_<shape>: a name pandas and R take as it is (no dots)


def level_columns(rendered) -> dict:
    return {f"level.{name}": level for name, level in rendered.levels.items()}


def _points(points: dict, prefix: str) -> dict:
    out = {}
    for name, (x, y, visible) in points.items():
        out[f"{prefix}{name}.x"], out[f"{prefix}{name}.y"], out[f"{prefix}{name}.visible"] = x, y, visible
    return out


def landmark_columns(rendered) -> dict:
    return _points(rendered.landmarks, "lm.")


def mediapipe_columns(rendered) -> dict:
    return _points(rendered.mediapipe, "")


def arkit_columns(rendered) -> dict:
    return {f"{ARKIT_PREFIX}{name}": weight for name, weight in rendered.arkit.items()}


COLUMN_GROUPS = (level_columns, landmark_columns, mediapipe_columns, arkit_columns)


def row(item: Item, rendered) -> dict:
    """The metadata row of ``item`` drawn as ``rendered`` (plain JSON types)."""
    out: dict = {"id": item.id, "file": item.file}
    if item.frame is not None:
        out["frame"], out["ramp"] = item.frame, item.ramp
    out.update(item.factors)
    for group in COLUMN_GROUPS:
        out.update(group(rendered))
    return out


def _columns(rows: list[dict]) -> list[str]:
    seen: dict[str, None] = {}
    for r in rows:
        for key in r:
            seen.setdefault(key, None)
    return list(seen)


def write(rows: list[dict], out: Path) -> tuple[Path, Path]:
    """metadata.parquet and metadata.csv in ``out`` (each replaced atomically)."""
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq
    columns = _columns(rows)
    table = pa.Table.from_pylist([{c: r.get(c) for c in columns} for r in rows])
    paths = out / "metadata.parquet", out / "metadata.csv"
    buffer = pa.BufferOutputStream()
    pq.write_table(table, buffer)
    write_atomic(paths[0], buffer.getvalue().to_pybytes())
    text = io.BytesIO()
    pacsv.write_csv(table, text)
    write_atomic(paths[1], text.getvalue())
    return paths


def read(path: Path) -> list[dict]:
    """The rows of a metadata.parquet (for tests and tools)."""
    import pyarrow.parquet as pq
    return pq.read_table(path).to_pylist()
