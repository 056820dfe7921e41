"""A parsed config file and typed, checked access to its tables; every failure is one line at
the key (see the package docstring)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Iterable

from puppeteer.configfile.messages import ConfigError, check_number, describe, dotted, range_text
from puppeteer.configfile.positions import Positions
from puppeteer.errors import unknown_name

_MISSING = object()


class Document:
    """A parsed file: its ``data``, its text and where its keys are; ``root`` is the top table."""

    def __init__(self, path: Path, text: str, data: dict, what: str = "config file") -> None:
        self.path, self.text, self.data, self.what = path, text, data, what
        self._positions: Positions | None = None

    @property
    def positions(self) -> Positions:
        if self._positions is None:
            self._positions = Positions(self.text)
        return self._positions

    @property
    def root(self) -> "Table":
        return Table(self, (), self.data)

    def error(self, keypath: Iterable, message: str, named: bool = True) -> ConfigError:
        """One line at ``keypath``'s position: ``FILE:LINE:COL: key.path: message`` (without the
        key path when ``named`` is False: the message names the key itself)."""
        keypath = tuple(keypath)
        line, col = self.positions.of(keypath)
        name = dotted(keypath) if named else ""
        return ConfigError(self.path, f"{name}: {message}" if name else message, line, col)

    def line_of(self, keypath: Iterable) -> int:
        return self.positions.of(tuple(keypath))[0]


class Table:
    """Typed, checked access to one table of a Document; every failure is a ConfigError there."""

    def __init__(self, doc: Document, keypath: tuple, data: dict) -> None:
        self.doc, self.keypath, self.data = doc, keypath, data

    # -- plumbing ---------------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return f"[{dotted(self.keypath)}]" if self.keypath else "the top level"

    def error(self, key: str | int | None, message: str) -> ConfigError:
        return self.doc.error(self.keypath + ((key,) if key is not None else ()), message)

    def __contains__(self, key: str) -> bool:
        return key in self.data

    def __iter__(self):
        return iter(self.data)

    def keys(self) -> list[str]:
        return list(self.data)

    def raw(self, key: str, default: Any = _MISSING) -> Any:
        """The value as parsed (no type check); required unless a default is given."""
        if key in self.data:
            return self.data[key]
        if default is _MISSING:
            raise self.doc.error(self.keypath, f"missing key {key!r} in {self.name}", named=False)
        return default

    def check_keys(self, allowed: Iterable[str], required: Iterable[str] = (), kind: str = "key") -> None:
        """Unknown keys (named, with the valid ones) and missing required keys are errors."""
        allowed = list(allowed)
        for key in self.data:
            if key not in allowed:
                bad = str(unknown_name(kind, key, allowed)).replace(f"{key!r}", f"{key!r} in {self.name}", 1)
                raise self.doc.error(self.keypath + (key,), bad, named=False)
        for key in required:
            if key not in self.data:
                raise self.doc.error(self.keypath, f"missing key {key!r} in {self.name} "
                                                   f"(required: {', '.join(required)})", named=False)

    # -- typed values -------------------------------------------------------------------------------
    def typed(self, key: str, kinds: type | tuple, expected: str, default: Any = _MISSING) -> Any:
        value = self.raw(key, default)
        if key not in self.data:
            return value
        kinds = kinds if isinstance(kinds, tuple) else (kinds,)
        if not isinstance(value, kinds) or (isinstance(value, bool) and bool not in kinds):
            raise self.error(key, f"expected {expected}, got {describe(value)}")
        return value

    def number(self, key: str, low: float = -math.inf, high: float = math.inf, default: Any = _MISSING,
               above: float | None = None) -> float:
        """A finite number in [low, high] (and > ``above`` when given), as a float."""
        value = self.typed(key, (int, float), "a number", default)
        if key not in self.data:
            return value
        return float(check_number(value, low, high, above, lambda m: self.error(key, m)))

    def integer(self, key: str, low: float = -math.inf, high: float = math.inf, default: Any = _MISSING) -> int:
        value = self.typed(key, int, "a whole number", default)
        if key in self.data and not low <= value <= high:
            raise self.error(key, f"{value} is outside {range_text(low, high)}")
        return value

    def string(self, key: str, default: Any = _MISSING, choices: Iterable[str] | None = None,
               kind: str = "value") -> str:
        value = self.typed(key, str, "a string", default)
        if key in self.data and choices is not None:
            choices = list(choices)
            if value not in choices:
                raise self.error(key, str(unknown_name(kind, value, choices)))
        return value

    def boolean(self, key: str, default: Any = _MISSING) -> bool:
        return self.typed(key, bool, "true or false", default)

    def numbers(self, key: str, count: int | None = None, low: float = -math.inf, high: float = math.inf,
                default: Any = _MISSING, above: float | None = None) -> tuple[float, ...]:
        """A list of finite numbers (exactly ``count`` of them when given), each in [low, high]."""
        value = self.typed(key, list, f"a list of {count or 'some'} numbers", default)
        if key not in self.data:
            return value
        if count is not None and len(value) != count:
            raise self.error(key, f"expected a list of {count} numbers, got {describe(value)}")
        out = []
        for v in value:
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise self.error(key, f"expected a list of numbers, got {describe(v)} in it")
            out.append(float(check_number(v, low, high, above, lambda m: self.error(key, m))))
        return tuple(out)

    def strings(self, key: str, default: Any = _MISSING) -> list[str]:
        value = self.typed(key, list, "a list of strings", default)
        if key in self.data and not all(isinstance(v, str) for v in value):
            bad = next(v for v in value if not isinstance(v, str))
            raise self.error(key, f"expected a list of strings, got {describe(bad)} in it")
        return list(value)

    def table(self, key: str, default: Any = _MISSING) -> "Table":
        """The sub-table ``key`` (an empty one when absent and ``default`` is ``{}``)."""
        if key not in self.data and default is _MISSING:
            raise self.doc.error(self.keypath, f"missing table [{dotted(self.keypath + (key,))}]", named=False)
        value = self.typed(key, dict, f"a table [{dotted(self.keypath + (key,))}]", default)
        return Table(self.doc, self.keypath + (key,), value)

    def tables(self) -> list[tuple[str, "Table"]]:
        """Every entry of this table, each of which must itself be a table."""
        return [(key, self.table(key)) for key in self.data]

    def array(self, key: str) -> list["Table"]:
        """An array of tables ``[[key]]`` (empty when absent)."""
        value = self.typed(key, list, f"an array of tables [[{dotted(self.keypath + (key,))}]]", [])
        out = []
        for i, item in enumerate(value):
            if not isinstance(item, dict):
                raise self.error(key, f"expected [[{key}]] tables, got {describe(item)} in the list")
            out.append(Table(self.doc, self.keypath + (key, i), item))
        return out
