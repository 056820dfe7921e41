"""Values to MIDI messages: feedback to controllers that can show values, and the simulator.

LED rings, button LEDs and motor faders display what they receive on the address they send on,
so feedback is the inverse of decoding: a control address and a 0..1 value become the messages
that would have produced that value. The simulator plays a device with the same encoding. Buttons and pads light with the profile's ``on`` value (127
by default) above one half and ``off`` below. Kinds that cannot be shown (program change,
aftertouch) give no messages.
"""

from __future__ import annotations

from functools import lru_cache

import mido

from puppeteer.inputs.midi import address as midi_address


def value_messages(address_text: str, value: float, on: int = 127, off: int = 0,
                      button: bool = False) -> list[mido.Message]:
    """Messages that set the control at ``address_text`` to ``value`` (0..1).

    Used for feedback (``button`` true for LEDs: on/off) and by the simulator, which plays a
    device by the same encoding (a note with ``button`` false strikes with velocity ``value``).
    """
    addr = midi_address.parse(address_text)
    if addr.channel is None:
        return []
    ch = addr.channel - 1
    value = min(1.0, max(0.0, float(value)))
    seven = round(value * 127)
    fourteen = round(value * 16383)
    if addr.kind == "cc":
        data = (on if value >= 0.5 else off) if button else seven
        return [mido.Message("control_change", channel=ch, control=addr.number, value=data)]
    if addr.kind == "note":
        vel = (on if value >= 0.5 else off) if button else seven
        if vel == 0:
            return [mido.Message("note_off", channel=ch, note=addr.number, velocity=0)]
        return [mido.Message("note_on", channel=ch, note=addr.number, velocity=vel)]
    if addr.kind == "cc14":
        assert addr.number is not None      # a cc14, nrpn or rpn address always has its number
        return [mido.Message("control_change", channel=ch, control=addr.number, value=fourteen >> 7),
                mido.Message("control_change", channel=ch, control=addr.number + 32, value=fourteen & 127)]
    if addr.kind in ("nrpn", "rpn"):
        sel = (99, 98) if addr.kind == "nrpn" else (101, 100)
        assert addr.number is not None
        cc = [(sel[0], addr.number >> 7), (sel[1], addr.number & 127), (6, fourteen >> 7), (38, fourteen & 127)]
        return [mido.Message("control_change", channel=ch, control=c, value=v) for c, v in cc]
    if addr.kind == "pitchbend":
        return [mido.Message("pitchwheel", channel=ch, pitch=fourteen - 8192)]
    return []


def value_bytes(address_text: str, value: float, on: int = 127, off: int = 0, button: bool = False) -> bytes:
    """The bytes of ``value_messages`` (the same messages on the wire), without building mido
    Messages: the simulator plays a thousand of them a second, and a real device sends bytes."""
    addr = _parsed(address_text)
    if addr.channel is None:
        return b""
    ch = addr.channel - 1
    value = min(1.0, max(0.0, float(value)))
    seven = round(value * 127)
    fourteen = round(value * 16383)
    number = addr.number if addr.number is not None else 0
    kind = addr.kind
    if kind == "cc":
        return bytes((0xB0 | ch, number, (on if value >= 0.5 else off) if button else seven))
    if kind == "note":
        vel = (on if value >= 0.5 else off) if button else seven
        return bytes((0x80 | ch, number, 0) if vel == 0 else (0x90 | ch, number, vel))
    if kind == "cc14":
        return bytes((0xB0 | ch, number, fourteen >> 7, 0xB0 | ch, number + 32, fourteen & 127))
    if kind in ("nrpn", "rpn"):
        sel = (99, 98) if kind == "nrpn" else (101, 100)
        pairs = ((sel[0], number >> 7), (sel[1], number & 127), (6, fourteen >> 7), (38, fourteen & 127))
        return bytes(b for c, v in pairs for b in (0xB0 | ch, c, v))
    if kind == "pitchbend":
        return bytes((0xE0 | ch, fourteen & 127, fourteen >> 7))
    return b""


@lru_cache(maxsize=1024)
def _parsed(address_text: str) -> midi_address.MidiAddress:
    """Addresses parsed once (a profile has a few dozen; the simulator asks per message)."""
    return midi_address.parse(address_text)
