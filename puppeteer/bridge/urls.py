"""Output URLs: ``vmc:[HOST][:PORT][?options]`` and ``osc-out:[HOST][:PORT][?options]``.

The host is 127.0.0.1 unless the URL writes another one (an avatar app on another machine is
the user's explicit choice, never a default). ``vmc:`` alone is 127.0.0.1:39539, the VMC
protocol's marionette port (VSeeFace, Warudo, VNyan, EVMC4U receive there); ``osc-out:`` alone
is 127.0.0.1:9001, one above the OSC input's default 9000 so a show that listens on ``osc:``
never hears itself. A single number is the port (``vmc:39540``); an IPv6 host is bracketed
(``vmc:[::1]:39539``).

Options, each at most once (an unknown or repeated one is refused with the valid names, by the
one URL option parser every input scheme uses):
``rate=N`` sends at most N bundles a second (default: one per frame, the most there is);
``presets=1`` (vmc only) adds the VRM 0.x preset expressions (Blink, A, I, U, E, O, Joy,
Angry, Sorrow, Fun) computed from the same ARKit weights.
"""

from __future__ import annotations

from dataclasses import dataclass
from urllib.parse import parse_qsl

from puppeteer.errors import UserError
from puppeteer.inputs.url import Option, read_options

DEFAULT_HOST = "127.0.0.1"
_RATE = Option("number", None, above=0.0, high=1000.0)      # bundles a second
SCHEMES = {
    "vmc": (39539, {"rate": _RATE, "presets": Option("flag", False)}, "vmc:[HOST][:PORT][?rate=N&presets=1]"),
    "osc-out": (9001, {"rate": _RATE}, "osc-out:[HOST][:PORT][?rate=N]"),
}


@dataclass(frozen=True)
class OutputSpec:
    scheme: str
    host: str
    port: int
    rate: float | None = None               # bundles per second at most; None: every frame
    presets: bool = False                   # vmc: the VRM presets too

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"{self.scheme}:{host}:{self.port}"


def parse_output(url: str) -> OutputSpec:
    """The spec of an output URL; UserError naming the URL and the forms it may take.

    Options go through the one URL option parser (``puppeteer.inputs.url.read_options``): an
    unknown or repeated key, or a bad value, is refused the way an input URL's is."""
    scheme, colon, rest = url.partition(":")
    if not colon or scheme not in SCHEMES:
        raise UserError(f"bad output {url!r}: unknown output kind {scheme!r}; valid: "
                        + ", ".join(form for _, _, form in SCHEMES.values()))
    default_port, options, form = SCHEMES[scheme]
    address, _, query = rest.partition("?")
    try:
        pairs = parse_qsl(query, keep_blank_values=True, strict_parsing=bool(query))
    except ValueError:
        raise UserError(f"bad options {query!r} in output {url!r}; expected key=value&key=value") from None
    values = read_options(pairs, options, url, form)
    host, port = _address(address, default_port, url, form)
    return OutputSpec(scheme, host, port, values["rate"], bool(values.get("presets", False)))


def _address(text: str, default_port: int, url: str, form: str) -> tuple[str, int]:
    if text.startswith("["):
        host, sep, tail = text[1:].partition("]")
        if not sep or (tail and not tail.startswith(":")):
            raise UserError(f"bad output {url!r}: an IPv6 host is written [HOST]:PORT; expected {form}")
        port_text = tail[1:]
    elif text.count(":") > 1:
        raise UserError(f"bad output {url!r}: write an IPv6 host in brackets; expected {form}")
    elif ":" in text:
        host, _, port_text = text.rpartition(":")
    elif text.isdigit() or not text:
        host, port_text = "", text                   # vmc:PORT, vmc:
    else:
        host, port_text = text, ""                   # vmc:HOST
    host = host or DEFAULT_HOST
    if not port_text:
        return host, default_port
    if not port_text.isdigit() or not 1 <= int(port_text) <= 65535:
        raise UserError(f"bad output {url!r}: port {port_text!r} is not a number in 1..65535; expected {form}")
    return host, int(port_text)
