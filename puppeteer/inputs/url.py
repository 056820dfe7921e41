"""The one parser of input URLs (``scheme:rest?key=value&...``) and of their options.

Every input scheme (midi, sim, hid, hidreplay, serial, osc, midifile) declares its options as a
table of ``Option`` and gets them back typed and checked from ``read_options``, so a typo is
never silently dropped and every scheme fails the same way, in one line that names the URL:

- an unknown key names the valid ones (``?deadzone=`` on a pad: "unknown option 'deadzone' in
  'hid:054c:09cc?deadzone=1'; valid options of hid: index, serial");
- a key given twice is refused (the last one winning would hide what the user wrote, e.g.
  ``host=127.0.0.1&host=0.0.0.0``);
- numbers are finite and in their range, flags are 1/0/true/false/yes/no/on/off, choices are
  one of their names.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any
from urllib.parse import parse_qsl

from puppeteer.errors import UserError, unknown_name

FLAGS = {"1": True, "true": True, "yes": True, "on": True, "0": False, "false": False, "no": False, "off": False}
KINDS = ("text", "number", "integer", "flag", "choice", "pair")


@dataclass(frozen=True)
class Option:
    """One URL option: its kind, default and limits.

    ``kind``: ``text`` (as written), ``number`` (a finite float), ``integer``, ``flag``
    (1/0/true/false...), ``choice`` (one of ``choices``) or ``pair`` (``low,high``: two finite
    numbers). ``low``/``high`` bound numbers and integers (inclusive; ``above`` is a strict
    lower bound, for "positive"); ``check`` is the scheme's own test of a value (an OSC host),
    run when the URL is read, so a show file refuses it at load, not when the device opens."""

    kind: str = "text"
    default: Any = None
    low: float = -math.inf
    high: float = math.inf
    above: float | None = None
    choices: tuple[str, ...] = ()
    check: Callable[[Any], Any] | None = None     # converts or refuses (UserError) the typed value

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown option kind {self.kind!r}; valid: {', '.join(KINDS)}")

    def expected(self) -> str:
        if self.kind == "flag":
            return "1 or 0 (true/false, yes/no, on/off)"
        if self.kind == "choice":
            return f"one of {', '.join(self.choices)}"
        if self.kind == "pair":
            return "two numbers low,high"
        what = "a whole number" if self.kind == "integer" else "a number"
        if self.above is not None:
            return f"{what} above {self.above:g}" + (f" up to {self.high:g}" if self.high < math.inf else "")
        if self.low > -math.inf or self.high < math.inf:
            return f"{what} in {self.low:g}..{self.high:g}"
        return what


@dataclass(frozen=True)
class SplitUrl:
    """A URL cut into its parts; ``pairs`` keeps every ``key=value`` in order, duplicates too."""

    url: str
    scheme: str
    rest: str
    pairs: tuple[tuple[str, str], ...]

    @property
    def base(self) -> str:
        """The URL as written, without its options (``hid:054c:09cc``)."""
        return self.url.partition("?")[0]


def split_url(url: str, forms: str = "") -> SplitUrl:
    """``scheme:rest?query`` -> parts; UserError for text that is not an input URL or whose
    query is not ``key=value&key=value``."""
    scheme, sep, rest = url.partition(":")
    if not sep or not scheme:
        raise UserError(f"not an input URL {url!r}" + (f"; forms: {forms}" if forms else ""))
    rest, _, query = rest.partition("?")
    try:
        pairs = parse_qsl(query, keep_blank_values=True, strict_parsing=bool(query))
    except ValueError:
        raise UserError(f"bad options {query!r} in input URL {url!r}; expected key=value&key=value") from None
    return SplitUrl(url, scheme.lower(), rest, tuple(pairs))


def read_options(pairs, options: dict[str, Option], url: str, form: str = "") -> dict[str, Any]:
    """Every option of ``options`` typed (its default when absent); UserError for an unknown or
    repeated key or a bad value, naming the URL, the key and what would be right."""
    seen: dict[str, str] = {}
    for key, text in pairs:
        if key not in options:
            message = str(unknown_name("option", key, options)) if options else \
                f"unknown option {key!r}; this scheme takes no options"
            raise UserError(message.replace(f"{key!r}", f"{key!r} in {url!r}", 1)
                            + (f" (form: {form})" if form else ""))
        if key in seen:
            raise UserError(f"option {key!r} given twice in {url!r} ({seen[key]!r} and {text!r}); give it once")
        seen[key] = text
    out = {}
    for key, option in options.items():
        if key in seen:
            value = _value(key, seen[key], option, url)
            out[key] = option.check(value) if option.check is not None else value
        else:
            out[key] = option.default
    return out


def _value(key: str, text: str, option: Option, url: str) -> Any:
    def bad() -> UserError:
        return UserError(f"bad value {text!r} for option {key!r} in {url!r}; expected {option.expected()}")

    if option.kind == "text":
        return text
    if option.kind == "flag":
        if text.lower() not in FLAGS:
            raise bad()
        return FLAGS[text.lower()]
    if option.kind == "choice":
        if text not in option.choices:
            raise UserError(str(unknown_name(f"{key}", text, option.choices)).replace(
                f"{text!r}", f"{text!r} in {url!r}", 1))
        return text
    if option.kind == "pair":
        parts = text.split(",")
        if len(parts) != 2:
            raise bad()
        return tuple(_number(p, option, bad) for p in parts)
    if option.kind == "integer":
        try:
            value = int(text)
        except ValueError:
            raise bad() from None
        return int(_bounded(value, option, bad))
    return _bounded(_number(text, option, bad), option, bad)


def _number(text: str, option: Option, bad) -> float:
    try:
        value = float(text)
    except ValueError:
        raise bad() from None
    if not math.isfinite(value):
        raise bad()
    return value


def _bounded(value: float, option: Option, bad) -> float:
    if not option.low <= value <= option.high or (option.above is not None and not value > option.above):
        raise bad()
    return value


def _nobody(rest: str, options: dict[str, Any]) -> str | None:
    return None


@dataclass(frozen=True)
class Scheme:
    """One kind of input URL: how to open it (``open(rest, options, queue)``), the form to show,
    its options, and which device profile (by name) a URL of it names (``identify(rest,
    options)``; None: no profile, or not known until the device is open)."""

    open: Callable[[str, dict[str, Any], Any], Any]
    form: str
    options: dict[str, Option] = field(default_factory=dict)
    identify: Callable[[str, dict[str, Any]], str | None] = _nobody
    unknown: str = "no device profile in devices/ knows it"   # why identify can say None
