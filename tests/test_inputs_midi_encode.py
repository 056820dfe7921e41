"""The simulator's bytes (``value_bytes``) are the bytes of the messages feedback sends
(``value_messages``) for every kind of address, value and button setting."""

from __future__ import annotations

from puppeteer.inputs.midi.bytestream import ByteStream
from puppeteer.inputs.midi.encode import value_bytes, value_messages

ADDRESSES = ["cc:1:7", "cc:16:0", "note:3:60", "note:10:127", "cc14:2:1", "nrpn:1:1000", "rpn:4:0",
             "pitchbend:1", "pitchbend:16", "cc:*:7", "program:1", "aftertouch:2"]
VALUES = [0.0, 1e-3, 0.25, 0.4999, 0.5, 0.75, 0.999, 1.0, -0.5, 2.0]


def test_value_bytes_are_the_bytes_of_value_messages():
    checked = 0
    for address in ADDRESSES:
        for value in VALUES:
            for button, on, off in ((False, 127, 0), (True, 127, 0), (True, 100, 5)):
                wire = b"".join(bytes(m.bytes()) for m in value_messages(address, value, on, off, button))
                assert value_bytes(address, value, on, off, button) == wire, (address, value, button)
                checked += bool(wire)
    assert checked > 200          # most combinations make messages (program and wildcards none)


def test_a_stream_of_value_bytes_reads_back_as_the_messages():
    stream = ByteStream()
    wire = b"".join(value_bytes(a, v) for a in ADDRESSES for v in VALUES)
    expected = [m for a in ADDRESSES for v in VALUES for m in value_messages(a, v)]
    assert stream.feed(wire) == expected and not stream.bad
    chunked = ByteStream()                           # the same bytes in odd chunks, as a list of ints
    got = [m for i in range(0, len(wire), 5) for m in chunked.feed(list(wire[i:i + 5]))]
    assert got == expected and not chunked.bad
