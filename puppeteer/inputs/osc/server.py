"""The OSC input source: a UDP server (python-osc's packet parser) bound to 127.0.0.1.

Why localhost by default: an OSC port drives the face with no authentication, so it listens
only on the loopback interface unless the user passes another host explicitly (``host=`` here,
``osc:9000?host=0.0.0.0`` as a URL) to accept a phone or tablet on the network.

``OscSource`` is an InputSource whose ``_read`` waits at most ``read_timeout`` for a datagram
and then takes whatever else is queued without blocking. Each datagram is parsed with
``pythonosc.osc_packet.OscPacket`` (messages and nested bundles); a datagram that does not
parse is dropped and counted in ``bad['malformed']``, arguments that are not finite numbers in
``bad['non_numeric']``. Events carry the address as the control name (see ``addresses``).

What the reader does not take in time (a flood, while it keeps to its junk budget: source.py)
the kernel drops when the socket's buffer is full. On Linux the socket asks for the kernel's
drop counter with every datagram (``SO_RXQ_OVFL``), so those datagrams are counted too, in
``bad['overflow']``, as soon as the next datagram arrives. ``intake['datagrams']`` counts what
was read: each one gave events or is in ``bad['malformed']`` (or had only non-numeric
arguments, ``bad['non_numeric']``).
"""

from __future__ import annotations

import ipaddress
import logging
import socket
import sys
import threading
import time

from puppeteer.inputs.events import ControlEvent, EventQueue
from puppeteer.inputs.osc.addresses import control_names, normalise, numeric
from puppeteer.inputs.osc.packet import parse_datagram
from puppeteer.inputs.source import DeviceUnavailable, InputSource
from puppeteer.inputs.waitable import WaitableStatus

log = logging.getLogger(__name__)
DEFAULT_PORT = 9000
DEFAULT_HOST = "127.0.0.1"
MAX_DATAGRAM = 65535
DRAIN_LIMIT = 64    # datagrams per read: a read stays short, so its pause (source.py) is too
#: Linux's option that attaches the socket's drop counter to each datagram (asm-generic/socket.h;
#: the socket module does not name it)
SO_RXQ_OVFL = getattr(socket, "SO_RXQ_OVFL", 40) if sys.platform.startswith("linux") else None
_ANCILLARY = socket.CMSG_SPACE(4)


class OscSource(WaitableStatus, InputSource):
    """Events from OSC messages on a UDP port; see the module docstring."""

    def __init__(self, queue: EventQueue, port: int = DEFAULT_PORT, host: str = DEFAULT_HOST,
                 name: str = "osc") -> None:
        super().__init__(name, queue)
        self.host, self.port = host, port
        self.bound = threading.Event()
        self.address: tuple[str, int] | None = None
        self.messages = 0
        self._sock: socket.socket | None = None
        self._counts_drops = False
        self._drops = 0                 # the kernel's drop counter when last told (uint32)

    def _open(self) -> None:
        try:
            family = socket.AF_INET6 if ":" in self.host else socket.AF_INET
            sock = socket.socket(family, socket.SOCK_DGRAM)
            sock.bind((self.host, self.port))
        except OSError as exc:
            raise DeviceUnavailable(f"cannot listen for OSC on {self.host}:{self.port}: "
                                    f"{exc.strerror or exc}") from None
        self._sock, self._drops = sock, 0
        self._counts_drops = _ask_for_drops(sock)
        self.address = sock.getsockname()[:2]
        self.bound.set()
        if self.notice:
            log.warning("%s", self.notice)

    @property
    def notice(self) -> str | None:
        """What the performer must know about where this port listens: None on loopback, else
        the bound address (anyone who can reach it can drive the face)."""
        if self.address is None or ipaddress.ip_address(self.address[0]).is_loopback:
            return None
        host, port = self.address
        where = "every network interface" if ipaddress.ip_address(host).is_unspecified else "the network"
        shown = f"[{host}]" if ":" in host else host
        return f"OSC listening on {where} at {shown}:{port}: anyone who can reach it can drive the face"

    def _read(self, timeout: float) -> list[ControlEvent]:
        sock = self._sock
        assert sock is not None         # _read runs only between _open and _close
        out: list[ControlEvent] = []
        sock.settimeout(timeout)
        counts_drops, intake = self._counts_drops, self.intake
        for _ in range(DRAIN_LIMIT):
            try:
                if counts_drops:
                    data, ancillary, _, _ = sock.recvmsg(MAX_DATAGRAM, _ANCILLARY)
                    for _, kind, payload in ancillary:
                        if kind == SO_RXQ_OVFL:
                            self._told_drops(payload)
                else:
                    data = sock.recv(MAX_DATAGRAM)
            except (socket.timeout, BlockingIOError):
                break
            except OSError:
                break  # e.g. ICMP port unreachable echoes; a UDP server has no peer to lose
            intake["datagrams"] += 1
            out.extend(self.events_from(data))
            sock.settimeout(0.0)
        return out

    def _told_drops(self, payload: bytes) -> None:
        """Count the datagrams the kernel dropped since it last said (its counter wraps)."""
        total = int.from_bytes(payload[:4], sys.byteorder)
        dropped = (total - self._drops) & 0xFFFFFFFF
        if dropped:
            self.bad["overflow"] += dropped
            self._drops = total

    def events_from(self, data: bytes, now: float | None = None) -> list[ControlEvent]:
        """The events one datagram carries (bad ones counted)."""
        messages = parse_datagram(data)
        if messages is None:
            self.bad["malformed"] += 1
            return []
        now = time.monotonic() if now is None else now
        out = []
        for address, params in messages:
            self.messages += 1
            given = [numeric(p) for p in params]
            values = [v for v in given if v is not None]
            if not given or len(values) < len(given):
                self.bad["non_numeric"] += 1
                if not values:
                    continue
            kind = "button" if all(isinstance(p, bool) for p in params) else "osc"
            for control, raw in zip(control_names(address, len(values)), values):
                out.append(ControlEvent(self.name, control, raw, normalise(control, raw), now,
                                        kind=kind, velocity=1.0 if kind == "button" and raw else 0.0))
        return out

    def _close(self) -> None:
        self.bound.clear()
        if self._sock is not None:
            sock, self._sock = self._sock, None
            sock.close()


def _ask_for_drops(sock: socket.socket) -> bool:
    """Have the kernel attach its drop counter to each datagram, where it can (Linux)."""
    if SO_RXQ_OVFL is None:
        return False
    try:
        sock.setsockopt(socket.SOL_SOCKET, SO_RXQ_OVFL, 1)
    except OSError:
        return False
    return True
