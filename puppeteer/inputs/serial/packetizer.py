"""What every slider-box packetizer has: the counters the adapter and the soak read, and the
buffer of bytes waiting for the rest of their frame.

A packetizer (in the sense of pyserial's ``serial.threaded``) is fed whatever bytes arrived and
returns complete frames; it never raises on junk but counts it in ``bad`` by reason. The
protocols (lines.py, framed.py, firmata.py) differ only in ``feed`` and what ``reset`` forgets.
"""

from __future__ import annotations

from collections import Counter

#: a box without a configured width must send this many frames of one width in a row before
#: that width is believed: one noise line ``7`` must not fix an 8-slider box at one channel
SETTLE_FRAMES = 3


class Packetizer:
    """Base of the serial protocols: ``bad`` (junk by reason), ``frames`` (complete frames read),
    ``channels`` (expected per frame; None learns it, see ``settled``) and the pending bytes."""

    name = "packetizer"

    def __init__(self, channels: int | None = None) -> None:
        self.configured = channels
        self.channels = channels
        self.bad: Counter[str] = Counter()
        self.frames = 0
        self.reset()

    def reset(self) -> None:
        """Forget buffered bytes and a learned width (after opening or reopening a port: the
        box plugged back in may be another one)."""
        self._buffer = bytearray()
        self.channels = self.configured
        self._candidate: int | None = None
        self._seen = 0

    def settled(self, width: int) -> bool:
        """True when a frame of ``width`` values may be used; counts the reason when not.

        With a configured width only that width passes (``field_count``). Without one, the width
        is learned once ``SETTLE_FRAMES`` frames in a row agree; frames before that are held back
        as ``unsettled_width``, so a noise line is never taken for the box's width.
        """
        if self.channels is not None:
            if width == self.channels:
                return True
            self.bad["field_count"] += 1
            return False
        if width == self._candidate:
            self._seen += 1
        else:
            self._candidate, self._seen = width, 1
        if self._seen >= SETTLE_FRAMES:
            self.channels = width
            return True
        self.bad["unsettled_width"] += 1
        return False

    @property
    def buffered(self) -> int:
        """Bytes held waiting for the rest of their frame (lost if the port closes now)."""
        return len(self._buffer)

    def greeting(self) -> bytes:
        """Bytes to send to the device after opening (none but for Firmata's report request)."""
        return b""
