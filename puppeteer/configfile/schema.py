"""Declarative schemas for config files whose keys are read by code: a table of ``Field`` and
``Section`` entries, checked in one pass, every failure a ``ConfigError`` at its key.

A schema says what each key is (kind, range, choices, required); ``check`` reads a table
against it and returns a ``Checked`` view: the typed values, and errors placed at any key for
what only the caller can judge (a file that must exist, a name that must be known to an upper
layer). Checks that belong to upper layers are passed in by name (``checks``: plain injection),
so this module imports nothing above ``configfile``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from puppeteer.configfile.document import Table
from puppeteer.errors import UserError

KINDS = ("string", "boolean", "integer", "number", "strings", "table")
Check = Callable[[Any], Any]


@dataclass(frozen=True)
class Field:
    """One key: its ``kind`` (string, boolean, integer, number, strings (a list of strings, or
    one string), table (free)), its limits, and ``check``, the name of a caller-supplied
    check that converts or refuses the value (UserError), placed at the key."""

    kind: str
    low: float = -math.inf
    high: float = math.inf
    choices: tuple[str, ...] | None = None
    check: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown field kind {self.kind!r}; valid: {', '.join(KINDS)}")


@dataclass(frozen=True)
class Section:
    """A table (``[name]``), or an array of tables (``[[name]]``, ``many``), or a free table
    whose every entry has the schema ``entries`` (``[presets.<name>]``, ``[keys]``)."""

    fields: dict[str, Field | Section] = field(default_factory=dict)
    many: bool = False
    required: tuple[str, ...] = ()
    hint: str = ""                          # what a missing required key should look like
    entries: Field | Section | None = None


class Checked:
    """The typed values of one checked table, and errors at its keys."""

    def __init__(self, table: Table, values: dict[str, Any]) -> None:
        self.table, self.values = table, values

    def __contains__(self, key: str) -> bool:
        return key in self.values

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    def get(self, key: str, default: Any = None) -> Any:
        return self.values.get(key, default)

    def items(self):
        return self.values.items()

    def error(self, key: str | None, message: str) -> UserError:
        return self.table.error(key, message)


def check(table: Table, section: Section, checks: Mapping[str, Check] | None = None) -> Checked:
    """Read ``table`` against ``section``: unknown keys (with the valid ones), missing required
    keys, kinds, ranges, choices and the named ``checks`` (a check not supplied is skipped)."""
    checks = checks or {}
    if section.entries is not None:
        return Checked(table, {key: _value(table, key, section.entries, checks) for key in table.keys()})
    table.check_keys(section.fields)
    for key in section.required:
        if key not in table:
            hint = f" ({section.hint})" if section.hint else ""
            raise table.error(None, f"{table.name} needs {key}{hint}")
    return Checked(table, {key: _value(table, key, section.fields[key], checks) for key in table.keys()})


def _value(table: Table, key: str, schema: Field | Section, checks: Mapping[str, Check]) -> Any:
    if isinstance(schema, Section):
        if schema.many:
            return [check(t, schema, checks) for t in table.array(key)]
        return check(table.table(key), schema, checks)
    kind = schema.kind
    value: Any
    if kind == "string":
        value = table.string(key, choices=schema.choices, kind=key)
    elif kind == "boolean":
        value = table.boolean(key)
    elif kind == "integer":
        value = table.integer(key, schema.low, schema.high)
        if schema.choices is not None and str(value) not in schema.choices:
            raise table.error(key, f"{value} is not allowed; valid: {', '.join(schema.choices)}")
    elif kind == "number":
        value = table.number(key, schema.low, schema.high)
    elif kind == "strings":
        value = [table.string(key)] if isinstance(table.raw(key), str) else table.strings(key)
    else:
        value = table.table(key).data
    if schema.check is not None and schema.check in checks:
        try:
            value = checks[schema.check](value)
        except UserError as exc:
            raise table.error(key, str(exc)) from None
    return value


def section_of(table: Table, key: str, section: Section, checks: Mapping[str, Check] | None = None) -> Checked:
    """The checked sub-table ``key`` (empty when absent)."""
    return check(table.table(key, {}), section, checks)
