"""Firmata analog reports, since many Arduinos already run StandardFirmata.

Firmata is MIDI-shaped: a status byte (high bit set) then 7-bit data bytes. We read only the
analog message ``0xE0 | pin, lsb, msb`` (a 14-bit value, 0..1023 from a 10-bit ADC) and skip
the rest: digital port messages, the version report, and SysEx blocks (``0xF0 .. 0xF7``, bounded
so a missing end byte cannot swallow the stream). On open we ask the board to report the
analog pins we listen to (``0xC0 | pin, 1``). Unknown status bytes and stray data bytes are
counted in ``bad``; nothing raises.

Unlike the frame protocols, Firmata reports one pin at a time, so ``feed`` returns partial
frames: dicts of {channel: value}.
"""

from __future__ import annotations

from puppeteer.inputs.serial.packetizer import Packetizer

ANALOG = 0xE0
REPORT_ANALOG = 0xC0
SYSEX_START, SYSEX_END = 0xF0, 0xF7
MAX_SYSEX = 1024
MAX_ANALOG_PINS = 16  # the pin is the low nibble of the analog status byte
# data bytes that follow each status we know but ignore
_DATA_LENGTH = {0x90: 2, 0xC0: 1, 0xD0: 1, 0xF4: 2, 0xF5: 2, 0xF9: 2, 0xFF: 0}


class FirmataPacketizer(Packetizer):
    """Analog pin values from a Firmata byte stream; see the module docstring."""

    name = "firmata"

    def __init__(self, pins: int = 8, maximum: int = 1023) -> None:
        self.pins = pins
        self.maximum = maximum
        super().__init__(pins)

    def reset(self) -> None:
        super().reset()
        self._status: int | None = None
        self._data: list[int] = []
        self._sysex = 0

    @property
    def buffered(self) -> int:
        """Data bytes of the message being read (Firmata keeps them in ``_data``)."""
        return len(self._data)

    def greeting(self) -> bytes:
        """Ask the board to start reporting our analog pins."""
        return bytes(b for pin in range(self.pins) for b in (REPORT_ANALOG | pin, 1))

    def feed(self, data: bytes) -> list[dict[int, float]]:
        out: list[dict[int, float]] = []
        for byte in data:
            if self._sysex:
                self._sysex = 0 if byte == SYSEX_END else self._sysex + 1
                if self._sysex > MAX_SYSEX:
                    self.bad["overlong_sysex"] += 1
                    self._sysex = 0
                continue
            if byte & 0x80:
                if self._status is not None and self._data:
                    self.bad["truncated_message"] += 1
                self._data = []
                if byte == SYSEX_START:
                    self._status, self._sysex = None, 1
                elif byte & 0xF0 == ANALOG or (byte & 0xF0 if byte < 0xF0 else byte) in _DATA_LENGTH:
                    self._status = byte
                else:
                    self.bad["unknown_status"] += 1
                    self._status = None
                continue
            if self._status is None:
                self.bad["stray_data"] += 1
                continue
            self._data.append(byte)
            update = self._complete()
            if update is not None:
                out.append(update)
        return out

    def _complete(self) -> dict[int, float] | None:
        status = self._status
        assert status is not None      # data bytes are kept only after a status byte
        kind = status & 0xF0 if status < 0xF0 else status
        needed = 2 if kind == ANALOG else _DATA_LENGTH[kind]
        if len(self._data) < needed:
            return None
        lsb, msb = (self._data + [0, 0])[:2]
        self._data = []  # Firmata keeps running status: the next data pair reuses the status
        if kind != ANALOG:
            return None
        pin, value = status & 0x0F, lsb | msb << 7
        if pin >= self.pins:
            return None  # a pin we did not ask for
        if value > self.maximum:
            self.bad["out_of_range"] += 1
            return None
        self.frames += 1
        return {pin: value / self.maximum}
