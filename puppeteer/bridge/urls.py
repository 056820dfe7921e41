"""Output URLs: ``vmc:[HOST][:PORT][?options]`` and ``osc-out:[HOST][:PORT][?options]``.

The host is 127.0.0.1 unless the URL writes another one (an avatar app on another machine is
the user's explicit choice, never a default). ``vmc:`` alone is 127.0.0.1:39539, the VMC
protocol's marionette port (VSeeFace, Warudo, VNyan, EVMC4U receive there); ``osc-out:`` alone
is 127.0.0.1:9001, one above the OSC input's default 9000 so a show that listens on ``osc:``
never hears itself. A single number is the port (``vmc:39540``); an IPv6 host is bracketed
(``vmc:[::1]:39539``).

Options, each at most once (an unknown or repeated one is refused with the valid names):
``rate=N`` sends at most N bundles a second (default: one per frame, the most there is);
``presets=1`` (vmc only) adds the VRM 0.x preset expressions (Blink, A, I, U, E, O, Joy,
Angry, Sorrow, Fun) computed from the same ARKit weights.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from urllib.parse import parse_qsl

from puppeteer.errors import UserError, unknown_name

DEFAULT_HOST = "127.0.0.1"
SCHEMES = {
    "vmc": (39539, ("rate", "presets"), "vmc:[HOST][:PORT][?rate=N&presets=1]"),
    "osc-out": (9001, ("rate",), "osc-out:[HOST][:PORT][?rate=N]"),
}


@dataclass(frozen=True)
class OutputSpec:
    scheme: str
    host: str
    port: int
    rate: float | None = None               # bundles per second at most; None: every frame
    options: dict[str, str] = field(default_factory=dict, compare=False)

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"{self.scheme}:{host}:{self.port}"

    def flag(self, name: str) -> bool:
        return self.options.get(name, "0").lower() in ("1", "true", "yes", "on")


def parse_output(url: str) -> OutputSpec:
    """The spec of an output URL; UserError naming the URL and the forms it may take."""
    scheme, colon, rest = url.partition(":")
    if not colon or scheme not in SCHEMES:
        raise UserError(f"bad output {url!r}: unknown output kind {scheme!r}; valid: "
                        + ", ".join(form for _, _, form in SCHEMES.values()))
    default_port, allowed, form = SCHEMES[scheme]
    address, _, query = rest.partition("?")
    options: dict[str, str] = {}
    for key, value in parse_qsl(query, keep_blank_values=True):
        if key not in allowed:
            raise UserError(f"bad output {url!r}: {unknown_name('option', key, allowed)}")
        if key in options:
            raise UserError(f"bad output {url!r}: option {key!r} given twice")
        options[key] = value
    host, port = _address(address, default_port, url, form)
    rate = None
    if "rate" in options:
        try:
            rate = float(options["rate"])
        except ValueError:
            rate = -1.0
        if not 0 < rate <= 1000:
            raise UserError(f"bad output {url!r}: rate {options['rate']!r} must be a number of "
                            f"bundles per second in (0, 1000]")
    if "presets" in options and options["presets"].lower() not in ("0", "1", "true", "false", "yes", "no", "on", "off"):
        raise UserError(f"bad output {url!r}: presets={options['presets']!r}; valid: 0, 1")
    return OutputSpec(scheme, host, port, rate, options)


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
