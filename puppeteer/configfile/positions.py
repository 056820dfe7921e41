"""Where each key of a TOML text is: a light line scan, so errors found after parsing can point
at the key's own line and column (tomllib keeps no positions).

Linear in the text: headers are found by plain string search (a regular expression with three
overlapping whitespace runs took cubic time on a long header line: 33 s for a line of 2,000
spaces), and key paths are placed to at most ``MAX_DEPTH`` parts (each part's prefix is a
dictionary key, so a dotted name of k parts cost k^2 to place); deeper keys take the position of
their placed parent.
"""

from __future__ import annotations

import re
from typing import Iterable

MAX_DEPTH = 32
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
            header = _header(line)
            if header and not _KEY.match(line):
                parts = _parts(header[1])[:MAX_DEPTH]
                table = self._resolve(parts, counts)
                if header[0] == "[[":
                    index = counts.get(table, -1) + 1
                    counts[table] = index
                    table = table + (index,)
                self._place(table, (n, line.index("[") + 1))
                continue
            key = _KEY.match(line)
            if not key:
                continue
            path = (table + tuple(_parts(key.group(1))))[:MAX_DEPTH]
            self._place(path, (n, len(line) - len(line.lstrip()) + 1))
            rest = line[key.end():]
            for quote in ('"""', "'''"):
                if rest.count(quote) % 2:
                    in_string = quote
            if in_string:
                continue
            clean = _STRING.sub(lambda m: '"' + " " * (len(m.group()) - 2) + '"', _strip_comment(rest))
            depth = _depth(rest)
            if clean.lstrip().startswith("{"):
                offset = key.end()
                for inner in _INLINE_KEY.finditer(clean):
                    name = inner.group(1).strip("\"'")
                    if len(path) < MAX_DEPTH:
                        self.at.setdefault(path + (name,), (n, offset + inner.start(1) + 1))

    def _place(self, path: tuple, at: tuple[int, int]) -> None:
        """``path`` and its parents not placed yet (``[a.b]`` also defines ``a``) are at ``at``."""
        for end in range(1, len(path) + 1):
            self.at.setdefault(path[:end], at)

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


def _header(line: str) -> tuple[str, str] | None:
    """(``[`` or ``[[``, the name) of a table header line, else None; a name holds no brackets
    and the line may end in a comment."""
    text = line.strip()
    if not text.startswith("["):
        return None
    opener = "[[" if text.startswith("[[") else "["
    body = text[len(opener):]
    end = body.find("]")
    if end < 0:
        return None
    name, rest = body[:end].strip(), body[end + 1:]
    if not name or "[" in name:
        return None
    rest = rest[1:] if rest.startswith("]") else rest
    rest = rest.strip()
    if rest and not rest.startswith("#"):
        return None
    return opener, name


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
