"""Names of MIDI controls as strings: ``cc:1:7``, ``note:10:36``, ``pitchbend:1`` ...

A ControlEvent names its control by one of these addresses, device profiles give friendly names
to them (``fader1 = "cc:1:0"``) and mappings may use either. Channels are written 1..16, as on
the hardware and in manuals (mido counts 0..15); ``*`` stands for any channel in a mapping.
Keeping the format in one module is what lets the decoder, the feedback encoder and the mapping
loader agree on it.
"""

from __future__ import annotations

from dataclasses import dataclass

# kind -> (highest number, or None for kinds without a number)
KINDS: dict[str, int | None] = {
    "cc": 127, "cc14": 31, "nrpn": 16383, "rpn": 16383, "note": 127, "polytouch": 127,
    "aftertouch": None, "pitchbend": None, "program": None,
}
FORMS = ("cc:<ch>:<0-127>, cc14:<ch>:<0-31>, nrpn:<ch>:<0-16383>, rpn:<ch>:<0-16383>, "
         "note:<ch>:<0-127>, polytouch:<ch>:<0-127>, aftertouch:<ch>, pitchbend:<ch>, program:<ch> "
         "(ch 1-16 or *)")


@dataclass(frozen=True, slots=True)
class MidiAddress:
    """A parsed address; ``channel`` is 1..16 or None for any channel."""

    kind: str
    channel: int | None
    number: int | None = None

    def __str__(self) -> str:
        ch = "*" if self.channel is None else str(self.channel)
        return f"{self.kind}:{ch}" if self.number is None else f"{self.kind}:{ch}:{self.number}"

    def on_channel(self, channel: int | None) -> "MidiAddress":
        return MidiAddress(self.kind, channel, self.number)


def address(kind: str, channel: int, number: int | None = None) -> str:
    """Format an address from mido's 0-based channel (the hot path of the decoder)."""
    if number is None:
        return f"{kind}:{channel + 1}"
    return f"{kind}:{channel + 1}:{number}"


def parse(text: str) -> MidiAddress:
    """Parse ``text`` or raise ValueError naming the valid forms."""
    parts = text.strip().split(":")
    kind = parts[0].lower()
    if kind not in KINDS:
        raise ValueError(f"not a MIDI address {text!r}; forms: {FORMS}")
    top = KINDS[kind]
    if len(parts) != (2 if top is None else 3):
        raise ValueError(f"not a MIDI address {text!r}; forms: {FORMS}")
    channel = _number(parts[1], 1, 16, text, wildcard=True)
    number = None if top is None else _number(parts[2], 0, top, text)
    return MidiAddress(kind, channel, number)


def is_address(text: str) -> bool:
    try:
        parse(text)
    except ValueError:
        return False
    return True


def _number(text: str, low: int, high: int, whole: str, wildcard: bool = False) -> int | None:
    if wildcard and text == "*":
        return None
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or not low <= value <= high:
        raise ValueError(f"bad number {text!r} in MIDI address {whole!r}; expected {low}-{high}"
                         + (" or *" if wildcard else ""))
    return value
