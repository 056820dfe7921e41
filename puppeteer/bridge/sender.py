"""A UDP sender that never blocks the frame and says once when nobody is listening.

The socket is non-blocking and *connected* to the receiver: connecting a UDP socket costs
nothing on the wire, and it is what lets the kernel hand back the ICMP "port unreachable" of a
receiver that is not running as ``ConnectionRefusedError`` on a later send. That error (or a
full send buffer, ``BlockingIOError``, or any other ``OSError`` of a send) drops that datagram
only: the next frame sends again, so a receiver started later gets the face from its first
frame on. The first failure of a kind is said once through ``say`` (the overlay and the log).
While nobody listens, every other send is refused (the ICMP error of one datagram is reported
on the next send, which is then not sent), so the receiver is said to be back only after
``BACK_AFTER`` sends in a row went through.
"""

from __future__ import annotations

import errno
import logging
import socket
from collections.abc import Callable

from puppeteer.errors import UserError

log = logging.getLogger(__name__)

BACK_AFTER = 30                       # sends in a row without a refusal: the receiver is there
Say = Callable[[str, str], None]      # (text, level "info" | "warning")


def _log_say(text: str, level: str) -> None:
    (log.warning if level == "warning" else log.info)(text)


class UdpSender:
    """Sends datagrams to ``host:port``; ``sent``, ``dropped`` count what happened."""

    def __init__(self, host: str, port: int, name: str, say: Say | None = None) -> None:
        self.host, self.port, self.name = host, port, name
        self.say = say or _log_say
        self.sent = 0
        self.dropped = 0
        self.refused = False
        self._run = 0
        self._said: set[str] = set()
        try:
            info = socket.getaddrinfo(host, port, type=socket.SOCK_DGRAM)[0]
        except socket.gaierror as exc:
            raise UserError(f"{name}: cannot resolve host {host!r}: {exc.strerror or exc}") from None
        self._sock = socket.socket(info[0], socket.SOCK_DGRAM)
        self._sock.setblocking(False)
        try:
            self._sock.connect(info[4])
        except OSError as exc:
            self._sock.close()
            raise UserError(f"{name}: cannot send to {host}:{port}: {exc.strerror or exc}") from None

    def send(self, data: bytes) -> bool:
        """Send one datagram now, or drop it; True when the kernel took it."""
        try:
            self._sock.send(data)
        except ConnectionRefusedError:
            self.dropped += 1
            self._run = 0
            if not self.refused:
                self.refused = True
                self._once("refused", f"{self.name}: nothing is listening on {self.host}:{self.port} "
                                      f"(still sending; start the receiver any time)", "warning")
            return False
        except BlockingIOError:
            self.dropped += 1
            self._once("full", f"{self.name}: send buffer full, frames dropped", "warning")
            return False
        except OSError as exc:
            self.dropped += 1
            if exc.errno == errno.EMSGSIZE:
                self._once("size", f"{self.name}: a bundle of {len(data)} bytes is too big for UDP", "warning")
            else:
                self._once(f"os{exc.errno}", f"{self.name}: send failed: {exc.strerror or exc}", "warning")
            return False
        self.sent += 1
        self._run += 1
        if self.refused and self._run >= BACK_AFTER:
            self.refused = False
            self._said.discard("refused")
            self.say(f"{self.name}: sending to {self.host}:{self.port}", "info")
        return True

    def _once(self, key: str, text: str, level: str) -> None:
        if key not in self._said:
            self._said.add(key)
            self.say(text, level)

    def close(self) -> None:
        self._sock.close()
