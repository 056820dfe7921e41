"""Check a file against the shape of a known good one (for files whose schema is their shipped copy)."""

from __future__ import annotations

import math
from typing import Any

from puppeteer.configfile.document import Table
from puppeteer.configfile.messages import describe, kind_of

MAX_COUNT = 10_000               # whole numbers of a reference file are counts (rows, points)


def conform(table: Table, reference: dict) -> None:
    """Check ``table`` has the shape of ``reference`` (a known good file's data): the same keys,
    each value of the same kind (numbers, strings, booleans, lists of those, tables recursively).

    For files whose every key is a tuning number read by code (the procedural head), the
    shipped file is the schema: a user's copy may change values, never keys or kinds.
    """
    table.check_keys(reference, required=reference)
    for key, ref in reference.items():
        value = table.data[key]
        if isinstance(ref, dict):
            conform(table.table(key), ref)
        else:
            _same_kind(table, key, value, ref)


def _same_kind(table: Table, key: str, value: Any, ref: Any) -> None:
    """``value`` has the kind of ``ref``: flat lists keep their length, lists of lists their
    inner length (a curve may have more or fewer points, each point the same size)."""
    if not _fits(value, ref):
        expected = "a number" if isinstance(ref, float) else "a whole number" if _kind(ref) == "integer" \
            else kind_of(ref)
        raise table.error(key, f"expected {expected}, got {describe(value)}")
    if isinstance(value, float) and not math.isfinite(value):
        raise table.error(key, f"expected a finite number, got {value!r}")
    if _kind(ref) == "integer" and ref >= 1 and not 1 <= value <= MAX_COUNT:
        raise table.error(key, f"{value} is outside [1, {MAX_COUNT}] (a count, like the shipped {ref})")
    if isinstance(ref, list) and ref:
        nested = isinstance(ref[0], list)
        if not nested and len(value) != len(ref):
            raise table.error(key, f"expected a list of {len(ref)} values, got {describe(value)}")
        for item in value:
            if nested and (not isinstance(item, list) or len(item) != len(ref[0])):
                raise table.error(key, f"expected lists of {len(ref[0])} values, got {describe(item)} in it")
            _same_kind(table, key, item, ref[0])


def _fits(value: Any, ref: Any) -> bool:
    if isinstance(ref, float):
        return _kind(value) in ("integer", "number")
    return _kind(value) == _kind(ref)


def _kind(v: Any) -> str:
    return {"a boolean": "boolean", "an integer": "integer", "a number": "number"}.get(kind_of(v), kind_of(v))
