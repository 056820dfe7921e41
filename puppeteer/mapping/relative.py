"""Endless encoders in relative mode: decode the step a 7-bit value stands for, and accumulate.

Controllers disagree on how to send 'turned by n clicks'. The three common encodings:

- ``twos_complement``: 1..63 = +1..+63, 127..65 = -1..-63 (64 unused). Also known as "relative 1".
- ``binary_offset``: 64 = no change, 65.. = +1.., 63.. = -1.. ("relative 2", e.g. 65/63).
- ``sign_bit``: bit 6 is the sign, bits 0-5 the magnitude: 1..63 = +n, 65..127 = -(n-64)
  ("relative 3").

The accumulated value starts where the target is (an encoder has no position of its own, so it
never jumps) and is clamped to 0..1.
"""

from __future__ import annotations

ENCODINGS = ("twos_complement", "binary_offset", "sign_bit")


def decode(raw: int, encoding: str) -> int:
    """The signed step for a 7-bit relative value."""
    raw = int(raw) & 0x7F
    if encoding == "twos_complement":
        return raw - 128 if raw >= 64 else raw
    if encoding == "binary_offset":
        return raw - 64
    if encoding == "sign_bit":
        return -(raw & 0x3F) if raw & 0x40 else raw & 0x3F
    raise ValueError(f"unknown relative encoding {encoding!r}; valid: {', '.join(ENCODINGS)}")


class Accumulator:
    def __init__(self, step: float = 0.01) -> None:
        self.step = step
        self.value: float | None = None

    def reset(self) -> None:
        self.value = None

    def add(self, steps: float, current: float) -> float:
        base = current if self.value is None else self.value
        self.value = min(1.0, max(0.0, base + steps * self.step))
        return self.value
