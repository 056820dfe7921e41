"""Source URLs for OSC, for the ``open_source`` scheme table: ``osc:9000`` (127.0.0.1),
``osc:9000?host=0.0.0.0`` to listen on the network (explicitly only; see server.py)."""

from __future__ import annotations

from urllib.parse import parse_qs, urlsplit

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.osc.server import DEFAULT_HOST, DEFAULT_PORT, OscSource


def open_osc(spec: str, queue: EventQueue) -> OscSource:
    parts = urlsplit(f"x:{spec}")
    query = {k: v[-1] for k, v in parse_qs(parts.query).items()}
    try:
        port = int(parts.path) if parts.path else DEFAULT_PORT
    except ValueError:
        raise UserError(f"bad OSC port {parts.path!r}; expected a number like osc:9000") from None
    if not 0 <= port <= 65535:
        raise UserError(f"OSC port {port} outside 0..65535")
    return OscSource(queue, port, query.get("host", DEFAULT_HOST))


SCHEMES = {"osc": (open_osc, "osc:[PORT][?host=127.0.0.1]")}
