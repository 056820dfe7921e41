"""Parse one OSC datagram, rejecting malformed ones outright.

python-osc's ``OscPacket`` does the decoding (messages, nested bundles). It is lenient where
we want strictness: it logs a warning and skips arguments with unknown type tags and can read
past a truncated argument. ``well_formed`` checks the framing first (address, type tags, that
the arguments fill the packet exactly, bundle element sizes), so junk from the network is
dropped silently and counted by the caller, never logged per packet.
"""

from __future__ import annotations

from pythonosc.osc_packet import OscPacket

TYPE_TAGS = set("ifsbhtdcrmTFNI[]")


def _padded_string(data: bytes, start: int) -> tuple[str, int] | None:
    """An OSC string (NUL-terminated, padded to 4 bytes) at ``start``, and the offset after it."""
    end = data.find(b"\0", start)
    if end < 0:
        return None
    try:
        return data[start:end].decode("utf-8"), start + (end - start) // 4 * 4 + 4
    except UnicodeDecodeError:
        return None


def well_formed(data: bytes, depth: int = 0) -> bool:
    """Check the framing python-osc tolerates too kindly: type tags, bundle element sizes.

    python-osc logs a warning and skips arguments with unknown type tags; we drop such a packet
    instead, silently, as the malformed thing it is.
    """
    if depth > 8 or not data:
        return False
    if data.startswith(b"#bundle\0"):
        i = 16
        while i < len(data):
            if i + 4 > len(data):
                return False
            size = int.from_bytes(data[i:i + 4], "big")
            if size <= 0 or size % 4 or i + 4 + size > len(data) or \
                    not well_formed(data[i + 4:i + 4 + size], depth + 1):
                return False
            i += 4 + size
        return len(data) >= 16
    address = _padded_string(data, 0)
    if address is None or not address[0].startswith("/"):
        return False
    if address[1] >= len(data):
        return True  # no type tag string: an old-style message without arguments
    tags = _padded_string(data, address[1])
    if tags is None or not tags[0].startswith(",") or not set(tags[0][1:]) <= TYPE_TAGS:
        return False
    return _arguments_fit(data, tags[1], tags[0][1:])


_FIXED = {"i": 4, "f": 4, "c": 4, "r": 4, "m": 4, "h": 8, "t": 8, "d": 8}


def _arguments_fit(data: bytes, i: int, tags: str) -> bool:
    """True when the arguments the type tags announce fill the rest of the packet exactly."""
    for tag in tags:
        if tag in _FIXED:
            i += _FIXED[tag]
        elif tag == "s":
            string = _padded_string(data, i)
            if string is None:
                return False
            i = string[1]
        elif tag == "b":
            if i + 4 > len(data):
                return False
            size = int.from_bytes(data[i:i + 4], "big")
            i += 4 + (size + 3) // 4 * 4
        if i > len(data):
            return False
    return i == len(data)


def parse_datagram(data: bytes) -> list[tuple[str, list]] | None:
    """[(address, params)] for every message in a datagram, or None when it does not parse."""
    if not well_formed(data):
        return None
    try:
        return [(m.message.address, list(m.message.params)) for m in OscPacket(data).messages]
    except Exception:  # noqa: BLE001 - python-osc raises ParseError, and IndexError/struct.error on some junk
        return None
