"""How config problems are worded: the one-line ConfigError and the words for values and ranges."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any, Iterable

from puppeteer.errors import UserError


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


def check_number(value: Any, low: float, high: float, above: float | None, fail) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(f"expected a number, got {describe(value)}")
    if not math.isfinite(value):
        raise fail(f"expected a finite number, got {value!r}")
    if not low <= value <= high or (above is not None and not value > above):
        span = range_text(low, high) if above is None else f"greater than {above:g}" + (
            f" and at most {high:g}" if high != math.inf else "")
        raise fail(f"{value:g} is outside {span}" if above is None else f"{value:g} must be {span}")
    return value


def range_text(low: float, high: float) -> str:
    if high == math.inf:
        return f"{low:g} or more" if low != -math.inf else "any number"
    if low == -math.inf:
        return f"{high:g} or less"
    return f"[{low:g}, {high:g}]"
