"""OSC 1.0 messages and bundles as bytes, for senders that must not cost a frame.

A message whose address, type tags and string arguments do not change between frames (a VMC
``/VMC/Ext/Blend/Val "jawOpen" f``) is a constant prefix plus big-endian numbers: ``Message``
encodes the prefix once and packs only the numbers each frame, so a bundle of ~60 messages
costs a few tens of microseconds in Python instead of a millisecond through a generic builder.
The wire format (4-byte aligned NUL-padded strings, ``,`` type tag string, big-endian int32 /
float32, ``#bundle`` with a timetag and size-prefixed elements) is the OSC 1.0 specification's;
the tests decode it with python-osc.
"""

from __future__ import annotations

import struct

import numpy as np

IMMEDIATELY = b"\x00\x00\x00\x00\x00\x00\x00\x01"    # the OSC timetag "now"
_BUNDLE = b"#bundle\x00" + IMMEDIATELY


def osc_string(text: str) -> bytes:
    """A NUL-terminated string padded to a multiple of 4 bytes."""
    raw = text.encode("utf-8") + b"\x00"
    return raw + b"\x00" * (-len(raw) % 4)


class Message:
    """A message template: fixed address and leading string arguments, then ``tags`` numbers.

    ``tags``: the type tags of the numbers that change per frame, ``f`` (float32) or ``i``
    (int32), e.g. ``Message("/VMC/Ext/Blend/Val", ("jawOpen",), "f")``.
    """

    def __init__(self, address: str, strings: tuple[str, ...] = (), tags: str = "") -> None:
        if any(t not in "fi" for t in tags):
            raise ValueError(f"unsupported OSC type tags {tags!r} (f and i only)")
        self.address = address
        self.tags = tags
        self.prefix = osc_string(address) + osc_string("," + "s" * len(strings) + tags) + \
            b"".join(osc_string(s) for s in strings)
        self._pack = struct.Struct(">" + tags).pack if tags else None
        self.size = len(self.prefix) + 4 * len(tags)

    def encode(self, *numbers) -> bytes:
        return self.prefix + self._pack(*numbers) if self._pack is not None else self.prefix


def bundle(messages: list[bytes]) -> bytes:
    """An OSC bundle (timetag: immediately) of encoded messages."""
    parts = [_BUNDLE]
    for m in messages:
        parts.append(struct.pack(">i", len(m)))
        parts.append(m)
    return b"".join(parts)


class BundleTemplate:
    """A bundle whose layout is the same every frame: constant bytes with float32 slots.

    ``elements``: encoded constant messages (bytes) and ``Message`` templates whose per-frame
    arguments are floats only (``tags`` all ``f``). ``encode(values)`` writes the (n,) floats in
    element order into the slots with one numpy assignment, so the cost of a frame's bundle
    does not grow with the number of messages in it.
    """

    def __init__(self, elements: list) -> None:
        parts: list[bytes] = [_BUNDLE]
        offsets: list[int] = []
        at = len(_BUNDLE)
        for element in elements:
            if isinstance(element, Message):
                if any(t != "f" for t in element.tags):
                    raise ValueError(f"{element.address}: a bundle template holds float arguments only")
                body = element.prefix + b"\x00" * (4 * len(element.tags))
                start = at + 4 + len(element.prefix)
                offsets += [start + 4 * k for k in range(len(element.tags))]
            else:
                body = bytes(element)
            parts += [struct.pack(">i", len(body)), body]
            at += 4 + len(body)
        self._template = np.frombuffer(b"".join(parts), dtype=np.uint8).copy()
        self._slots = (np.array(offsets, dtype=np.intp)[:, None] + np.arange(4)).ravel()
        self.n = len(offsets)
        self._values = np.zeros(self.n, dtype=">f4")

    @property
    def size(self) -> int:
        return len(self._template)

    def encode(self, values) -> bytes:
        self._values[:] = values
        self._template[self._slots] = self._values.view(np.uint8)
        return self._template.tobytes()
