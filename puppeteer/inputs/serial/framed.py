"""The framed binary slider protocol (docs/serial-protocol.md), for boxes that send fast.

A text line costs up to 5 bytes per slider and a parser that cannot tell a cut line from a
short one; a frame costs 2 bytes per slider plus 3, says how long it is and carries a checksum,
so the reader can resynchronise on the next sync byte after any garbage. Frame layout:

    0xA5  N  v1_lo v1_hi  ...  vN_lo vN_hi  CRC

``N`` is the channel count (1..32), each value an unsigned 16-bit little-endian integer in
0..``maximum`` (1023 for an Arduino's 10-bit ADC), and CRC the CRC-8 (polynomial 0x07, initial
value 0, no reflection: "CRC-8/SMBUS") of every byte from ``N`` to the last value byte.
``encode`` builds frames (for the simulator and tests); ``FramedPacketizer`` reads them.
"""

from __future__ import annotations

import struct

from puppeteer.inputs.serial.packetizer import Packetizer

SYNC = 0xA5
MAX_CHANNELS = 32


def _crc8_bitwise(data: bytes | bytearray) -> int:
    crc = 0
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x07) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


_TABLE = [_crc8_bitwise(bytes([i])) for i in range(256)]


def crc8(data: bytes | bytearray) -> int:
    """CRC-8/SMBUS: polynomial x^8 + x^2 + x + 1, initial 0 (the Arduino sketch computes the same
    bit by bit; a table gives the same result 8 times faster)."""
    crc = 0
    for byte in data:
        crc = _TABLE[crc ^ byte]
    return crc


def encode(values: list[int]) -> bytes:
    """One frame carrying ``values`` (raw integers 0..65535)."""
    if not 1 <= len(values) <= MAX_CHANNELS:
        raise ValueError(f"a frame carries 1..{MAX_CHANNELS} channels, not {len(values)}")
    for v in values:
        if not 0 <= v <= 0xFFFF:
            raise ValueError(f"value {v} does not fit 16 bits")
    body = bytes((len(values),)) + _words(len(values)).pack(*values)
    return bytes((SYNC,)) + body + bytes((crc8(body),))


def _words(n: int) -> struct.Struct:
    """``n`` unsigned 16-bit little-endian values (the frame's body after N)."""
    found = _WORDS.get(n)
    if found is None:
        found = _WORDS[n] = struct.Struct(f"<{n}H")
    return found


_WORDS: dict[int, struct.Struct] = {}


class FramedPacketizer(Packetizer):
    """Find frames in a byte stream; count and skip everything else.

    ``feed`` returns a list of frames, each a list of values normalised by ``maximum``. A frame
    with a bad checksum, an impossible channel count, a channel count other than the configured
    one, or a value above ``maximum`` is counted in ``bad`` and skipped by moving one byte past its
    sync byte, so a real frame hiding behind a false sync byte is still found.
    """

    name = "framed"

    def __init__(self, channels: int | None = None, maximum: int = 1023) -> None:
        self.maximum = maximum
        super().__init__(channels)

    def feed(self, data: bytes) -> list[list[float]]:
        out: list[list[float]] = []
        buf = self._buffer
        buf += data
        i, end = 0, len(buf)   # consume by index, trim the buffer once at the end
        while i < end:
            start = buf.find(SYNC, i)
            if start < 0:
                self.bad["garbage_bytes"] += end - i
                i = end
                break
            if start > i:
                self.bad["garbage_bytes"] += start - i
                i = start
            if end - i < 2:
                break
            n = buf[i + 1]
            if not 1 <= n <= MAX_CHANNELS:
                self.bad["bad_length"] += 1
                i += 1
                continue
            if self.channels is not None and n != self.channels:
                # reject at once rather than wait for a frame of the wrong size, so a false sync
                # byte in front of a real frame does not hold that frame back
                self.bad["field_count"] += 1
                i += 1
                continue
            size = 3 + 2 * n
            if end - i < size:
                break
            frame = self._check(bytes(buf[i + 1:i + size - 1]), buf[i + size - 1], n)
            if frame is None:
                i += 1
                continue
            i += size
            self.frames += 1
            out.append(frame)
        del buf[:i]
        return out

    def _check(self, body: bytes, crc: int, n: int) -> list[float] | None:
        if crc8(body) != crc:
            self.bad["bad_checksum"] += 1
            return None
        if not self.settled(n):
            return None
        values = _words(n).unpack_from(body, 1)
        maximum = self.maximum
        if max(values) > maximum:
            self.bad["out_of_range"] += 1
            return None
        return [v / maximum for v in values]
