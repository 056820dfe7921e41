"""What every slider-box packetizer has: the counters the adapter and the soak read, and the
buffer of bytes waiting for the rest of their frame.

A packetizer (in the sense of pyserial's ``serial.threaded``) is fed whatever bytes arrived and
returns complete frames; it never raises on junk but counts it in ``bad`` by reason. The
protocols (lines.py, framed.py, firmata.py) differ only in ``feed`` and what ``reset`` forgets.
"""

from __future__ import annotations

from collections import Counter


class Packetizer:
    """Base of the serial protocols: ``bad`` (junk by reason), ``frames`` (complete frames read),
    ``channels`` (expected per frame, None for any) and the pending bytes."""

    name = "packetizer"

    def __init__(self, channels: int | None = None) -> None:
        self.channels = channels
        self.bad: Counter[str] = Counter()
        self.frames = 0
        self.reset()

    def reset(self) -> None:
        """Forget buffered bytes (after opening or reopening a port)."""
        self._buffer = bytearray()

    @property
    def buffered(self) -> int:
        """Bytes held waiting for the rest of their frame (lost if the port closes now)."""
        return len(self._buffer)

    def greeting(self) -> bytes:
        """Bytes to send to the device after opening (none but for Firmata's report request)."""
        return b""
