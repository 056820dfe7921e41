"""Read a TOML file safely: size limit, binary and UTF-8 checks, empty files, syntax errors as
FILE:LINE:COL (Python 3.11's TOMLDecodeError has no line attribute: its message is parsed).

TOML has ``nan`` and ``inf``; no setting of puppeteer means either (``gamma = nan`` made a
control dead), so every value of every file is checked here once, whatever reads it next:
a non-finite number is refused at its key's line."""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path

from puppeteer.configfile.document import Document
from puppeteer.configfile.messages import ConfigError, a

MAX_BYTES = 4 * 1024 * 1024      # no hand-written config comes near this; larger is not a config
_AT = re.compile(r"\s*\(at line (\d+), column (\d+)\)")
_AT_END = re.compile(r"\s*\(at end of document\)")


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
    return parse(raw, path, what, empty_hint, allow_empty)


def _too_big(path: Path, what: str) -> ConfigError:
    return ConfigError(path, f"too big for {a(what)}: more than {MAX_BYTES} bytes "
                             f"({MAX_BYTES // (1024 * 1024)} MiB is the limit)")


def parse(source: bytes | str, path: Path | str = "<config>", what: str = "config file",
          empty_hint: str = "", allow_empty: bool = False) -> "Document":
    """Parse TOML bytes or text already read (same checks and messages as ``read``)."""
    path = Path(path)
    if len(source) > MAX_BYTES:
        raise _too_big(path, what)
    text = _decode(source, path, what) if isinstance(source, bytes) else source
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
    doc = Document(path, text, data, what)
    where = _non_finite(data)
    if where is not None:
        keypath, value = where
        raise doc.error(keypath, f"expected a finite number, got {value!r} (nan and inf mean no setting)")
    return doc


def _non_finite(data: dict) -> tuple[tuple, float] | None:
    """The key path and value of the first NaN or infinity in ``data`` (walked without recursion:
    tomllib's own nesting limit bounds the depth, this walk adds none)."""
    stack: list[tuple[tuple, object]] = [((), data)]
    while stack:
        keypath, value = stack.pop()
        if isinstance(value, float):
            if not math.isfinite(value):
                return keypath, value
        elif isinstance(value, dict):
            stack.extend((keypath + (k,), v) for k, v in reversed(list(value.items())))
        elif isinstance(value, list):
            stack.extend((keypath + (i,), v) for i, v in reversed(list(enumerate(value))))
    return None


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
