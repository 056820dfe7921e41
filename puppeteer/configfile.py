"""The one reader of TOML files (configs, mappings, device profiles, shows): bad files are one line.

Performers and riggers edit these files by hand, sometimes during a show, so a file that is
truncated, binary, empty, huge, misspelt or of the wrong shape must never become a traceback.
Every loader reads through ``read`` (or ``parse`` for text it already holds) and validates
through ``Table``; every problem is a ``ConfigError`` (a UserError) of one line::

    FILE:LINE:COL: what is wrong

LINE:COL is where tomllib stopped for syntax errors, and the position of the key (or of its
table's header) for everything found after parsing. The position comes from a light scan of the
source text (``Positions``): best effort, but the message always names the file and the dotted
key path (``muscle.zygomatic_major_right.rs``; arrays of tables count from 1: ``device[2].url``).
Errors about the file as a whole (cannot read it, too big) name the file alone. The format is
documented in docs/config-errors.md.
"""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path
from typing import Any, Iterable

from puppeteer.errors import UserError, unknown_name

MAX_BYTES = 4 * 1024 * 1024      # no hand-written config comes near this; larger is not a config
MAX_COUNT = 10_000               # conform: whole numbers of a reference file are counts (rows, points)
_AT = re.compile(r"\s*\(at line (\d+), column (\d+)\)")
_AT_END = re.compile(r"\s*\(at end of document\)")
_MISSING = object()
KeyPath = tuple  # of str (table keys) and int (0-based index into an array of tables)


class ConfigError(UserError):
    """A problem in a config file, as one line ``FILE:LINE:COL: message`` (or ``FILE: message``)."""

    def __init__(self, path: Path | str, message: str, line: int | None = None, col: int | None = None) -> None:
        self.path, self.line, self.col = Path(path), line, col
        self.message = " ".join(str(message).split())      # one line, whatever the message held
        where = f"{path}:{line}:{col or 1}" if line else f"{path}"
        super().__init__(f"{where}: {self.message}")


def dotted(keypath: Iterable) -> str:
    """``("device", 1, "url")`` -> ``device[2].url`` (arrays of tables counted from 1)."""
    out = ""
    for part in keypath:
        if isinstance(part, int):
            out += f"[{part + 1}]"
        else:
            name = part if re.fullmatch(r"[A-Za-z0-9_-]+", part) else f'"{part}"'
            out += f".{name}" if out else name
    return out


def describe(value: Any) -> str:
    """A value as a message shows it, with its TOML kind: ``'fast' (a string)``."""
    text = repr(value)
    if len(text) > 60:
        text = text[:57] + "..."
    return f"{text} ({kind_of(value)})"


def a(what: str) -> str:
    """``what`` with its indefinite article: "a mapping file", "an expressions file"."""
    return f"{'an' if what[:1].lower() in 'aeiou' else 'a'} {what}"


def kind_of(value: Any) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int):
        return "an integer"
    if isinstance(value, float):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "a list"
    return f"a {type(value).__name__}"


# -- reading ----------------------------------------------------------------------------------
def read(path: Path | str, what: str = "config file", empty_hint: str = "", allow_empty: bool = False
         ) -> "Document":
    """Read and parse the TOML file at ``path``; ConfigError for anything that is not a TOML table.

    ``what`` names the kind of file in messages ("mapping file"); ``empty_hint`` says what an
    empty one should hold; ``allow_empty`` accepts one (a file about to be written into).
    """
    path = Path(path)
    try:
        with path.open("rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
    except OSError as exc:
        raise ConfigError(path, f"cannot read {what} ({exc.strerror or exc})") from None
    if len(raw) > MAX_BYTES:
        raise ConfigError(path, f"too big for {a(what)}: more than {MAX_BYTES} bytes "
                                f"({MAX_BYTES // (1024 * 1024)} MiB is the limit)")
    return parse(raw, path, what, empty_hint, allow_empty)


def parse(source: bytes | str, path: Path | str = "<config>", what: str = "config file",
          empty_hint: str = "", allow_empty: bool = False) -> "Document":
    """Parse TOML bytes or text already read (same checks and messages as ``read``)."""
    path = Path(path)
    if isinstance(source, bytes):
        if len(source) > MAX_BYTES:
            raise ConfigError(path, f"too big for {a(what)}: more than {MAX_BYTES} bytes")
        text = _decode(source, path, what)
    else:
        text = source
    if text.startswith("\ufeff"):
        text = text[1:]                     # a byte-order mark some editors write
    hint = f"; {empty_hint}" if empty_hint else ""
    if not text.strip() and not allow_empty:
        raise ConfigError(path, f"empty {what}{hint}", 1, 1)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _syntax(exc, path, text) from None
    except RecursionError:
        raise ConfigError(path, "TOML syntax error: values nested too deeply", 1, 1) from None
    if not data and not allow_empty:
        raise ConfigError(path, f"empty {what}: only comments, no settings{hint}", 1, 1)
    return Document(path, text, data, what)


def _decode(raw: bytes, path: Path, what: str) -> str:
    nul = raw.find(b"\x00")
    if nul >= 0:
        line, col = _line_col(raw, nul)
        raise ConfigError(path, f"binary data (a NUL byte), not a TOML {what}", line, col)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line, col = _line_col(raw, exc.start)
        raise ConfigError(path, f"not UTF-8 text (byte 0x{raw[exc.start]:02x}); {a(what)} is TOML, "
                                f"saved as UTF-8", line, col) from None


def _line_col(raw: bytes, offset: int) -> tuple[int, int]:
    start = raw.rfind(b"\n", 0, offset) + 1
    return raw.count(b"\n", 0, offset) + 1, offset - start + 1


def _syntax(exc: tomllib.TOMLDecodeError, path: Path, text: str) -> ConfigError:
    """tomllib's message "... (at line X, column Y)" as FILE:X:Y: (Python 3.11 has no lineno)."""
    message = str(exc)
    found = _AT.search(message)
    if found:
        line, col = int(found.group(1)), int(found.group(2))
    else:
        lines = text.splitlines() or [""]
        line, col = len(lines), len(lines[-1]) + 1     # "at end of document"
    message = _AT_END.sub(" (at the end of the file)", _AT.sub("", message))
    return ConfigError(path, f"TOML syntax error: {message}", line, col)


# -- where keys are -----------------------------------------------------------------------------
_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\[\]]+?)\s*\]\]?\s*(#.*)?$")
_KEY = re.compile(r"""^\s*((?:[A-Za-z0-9_-]+|"[^"]*"|'[^']*')(?:\s*\.\s*(?:[A-Za-z0-9_-]+|"[^"]*"|'[^']*'))*)\s*=""")
_INLINE_KEY = re.compile(r"""(?:^|[{,])\s*([A-Za-z0-9_-]+|"[^"]*")\s*=""")
_STRING = re.compile(r'"(?:[^"\\]|\\.)*"|\'[^\']*\'')


def _parts(key: str) -> list[str]:
    return [p.strip().strip("\"'") for p in re.findall(r'"[^"]*"|\'[^\']*\'|[^.]+', key) if p.strip()]


class Positions:
    """(line, column) of each key and table header in TOML text, found by a light scan.

    Handles tables, arrays of tables (their entries indexed from 0), dotted keys, one level of
    inline tables and values spanning lines (arrays, triple-quoted strings). Anything it cannot
    place falls back to the nearest enclosing table it did place.
    """

    def __init__(self, text: str) -> None:
        self.at: dict[tuple, tuple[int, int]] = {}
        counts: dict[tuple, int] = {}
        table: tuple = ()
        depth, in_string = 0, None
        for n, line in enumerate(text.splitlines(), 1):
            if in_string:
                if line.count(in_string) % 2:
                    in_string = None
                continue
            if depth > 0:
                depth += _depth(line)
                continue
            header = _HEADER.match(line)
            if header and not _KEY.match(line):
                parts = _parts(header.group(2))
                table = self._resolve(parts, counts)
                if header.group(1) == "[[":
                    index = counts.get(table, -1) + 1
                    counts[table] = index
                    self.at.setdefault(table, (n, line.index("[") + 1))
                    table = table + (index,)
                self.at.setdefault(table, (n, line.index("[") + 1))
                continue
            key = _KEY.match(line)
            if not key:
                continue
            path = table + tuple(_parts(key.group(1)))
            self.at.setdefault(path, (n, len(line) - len(line.lstrip()) + 1))
            rest = line[key.end():]
            for quote in ('"""', "'''"):
                if rest.count(quote) % 2:
                    in_string = quote
            if in_string:
                continue
            clean = _STRING.sub(lambda m: '"' + " " * (len(m.group()) - 2) + '"', _strip_comment(rest))
            depth = _depth(rest)
            if clean.lstrip().startswith("{"):
                offset = line.index(rest)
                for inner in _INLINE_KEY.finditer(clean):
                    name = inner.group(1).strip("\"'")
                    self.at.setdefault(path + (name,), (n, offset + inner.start(1) + 1))

    def _resolve(self, parts: list[str], counts: dict[tuple, int]) -> tuple:
        """A header's key path, with the current index of every array of tables it passes."""
        out: tuple = ()
        for i, p in enumerate(parts):
            out = out + (p,)
            if out in counts and i < len(parts) - 1:
                out = out + (counts[out],)
        return out

    def of(self, keypath: Iterable) -> tuple[int, int]:
        """The position of ``keypath``, else of its nearest placed parent, else (1, 1)."""
        path = tuple(keypath)
        while path:
            if path in self.at:
                return self.at[path]
            path = path[:-1]
        return 1, 1


def _strip_comment(text: str) -> str:
    out, quote = [], None
    for ch in text:
        if quote:
            out.append(ch)
            if ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
            out.append(ch)
        elif ch == "#":
            break
        else:
            out.append(ch)
    return "".join(out)


def _depth(text: str) -> int:
    clean = _STRING.sub('""', _strip_comment(text))
    return clean.count("[") + clean.count("{") - clean.count("]") - clean.count("}")


# -- validation -------------------------------------------------------------------------------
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
            raise self.error(key, f"{value} is outside {_range(low, high)}")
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


def check_number(value: Any, low: float, high: float, above: float | None, fail) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(f"expected a number, got {describe(value)}")
    if not math.isfinite(value):
        raise fail(f"expected a finite number, got {value!r}")
    if not low <= value <= high or (above is not None and not value > above):
        span = _range(low, high) if above is None else f"greater than {above:g}" + (
            f" and at most {high:g}" if high != math.inf else "")
        raise fail(f"{value:g} is outside {span}" if above is None else f"{value:g} must be {span}")
    return value


def _range(low: float, high: float) -> str:
    if high == math.inf:
        return f"{low:g} or more" if low != -math.inf else "any number"
    if low == -math.inf:
        return f"{high:g} or less"
    return f"[{low:g}, {high:g}]"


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
