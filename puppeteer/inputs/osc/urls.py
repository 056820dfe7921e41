"""Source URLs for OSC, for the ``open_source`` scheme table: ``osc:9000`` (127.0.0.1),
``osc:9000?host=0.0.0.0`` (or ``host=::``) to listen on the network.

An OSC port drives the face with no authentication, so the host is checked here, not guessed:
loopback (``127.0.0.1``, ``::1``, ``localhost``) by default; every interface only when the user
writes the wildcard out (``0.0.0.0`` or ``::``); one interface by its address. Forms that the
socket library would quietly widen to every interface (``host=0``, an empty ``host=``) and host
names (which can resolve to anything) are refused. A source bound off loopback carries a
``notice`` naming the bound address, which the live app shows on the overlay and logs.
"""

from __future__ import annotations

import ipaddress
from typing import Any

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.osc.server import DEFAULT_HOST, DEFAULT_PORT, OscSource
from puppeteer.inputs.url import Option, Scheme

FORM = "osc:[PORT][?host=127.0.0.1|0.0.0.0|::|<interface address>]"
LOOPBACK_NAMES = ("localhost",)


def check_host(host: str) -> str:
    """The address to bind: a literal IP (or ``localhost``); UserError for anything ambiguous."""
    if host.lower() in LOOPBACK_NAMES:
        return "127.0.0.1"
    try:
        return str(ipaddress.ip_address(host.strip("[]")))
    except ValueError:
        pass
    if host.strip() in ("", "0", "0.0", "0.0.0", "*"):
        raise UserError(f"OSC host {host!r} is ambiguous (it would listen on every interface); "
                        f"write host=0.0.0.0 (or host=::) for the network, or leave it out for 127.0.0.1")
    raise UserError(f"OSC host {host!r} is not an IP address; valid: 127.0.0.1 (the default), "
                    f"0.0.0.0 or :: (every interface), or one interface's address")


OPTIONS = {"host": Option("text", DEFAULT_HOST, check=check_host)}


def open_osc(rest: str, options: dict[str, Any], queue: EventQueue) -> OscSource:
    try:
        port = int(rest) if rest else DEFAULT_PORT
    except ValueError:
        raise UserError(f"bad OSC port {rest!r}; expected a number like osc:9000") from None
    if not 0 <= port <= 65535:
        raise UserError(f"OSC port {port} outside 0..65535")
    return OscSource(queue, port, options["host"])


SCHEMES = {"osc": Scheme(open_osc, FORM, OPTIONS)}
