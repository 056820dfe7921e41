"""Raw MIDI bytes to mido Messages, the way a driver delivers them, counting what is junk.

A controller on a DIN cable or a USB-MIDI bridge sends a byte stream, not messages: running
status (data bytes that reuse the previous channel status), real-time bytes (clock, active
sensing) interleaved anywhere, SysEx of any length, and on a bad cable, junk. mido's Parser
tokenises complete messages but resets on an interleaved real-time byte and drops running status,
so this class sits in front of it and does what ALSA's raw-MIDI decoder does: expand running
status, pass real-time bytes through without disturbing a message in progress, cap SysEx, and
count every byte it cannot use in ``bad`` instead of raising. Only complete, well-formed messages
leave it, each made a Message by ``mido.Message.from_bytes``, as mido's rtmidi backend does
with the complete messages the driver hands it.
"""

from __future__ import annotations

from collections import Counter

import mido

# data bytes that follow each status (channel messages by high nibble, system common by byte)
_CHANNEL_DATA = {0x80: 2, 0x90: 2, 0xA0: 2, 0xB0: 2, 0xC0: 1, 0xD0: 1, 0xE0: 2}
_COMMON_DATA = {0xF1: 1, 0xF2: 2, 0xF3: 1, 0xF6: 0}
_UNDEFINED = {0xF4, 0xF5, 0xF9, 0xFD}
SYSEX_START, SYSEX_END = 0xF0, 0xF7


class ByteStream:
    """Feed bytes in any chunking, get Messages out; never raises on byte values 0..255.

    Counters in ``bad`` (all are junk that was dropped, the stream resynchronises on the next
    status byte): ``stray_data`` (data byte with no status to belong to), ``truncated`` (a
    message cut short by a new status), ``truncated_sysex``, ``sysex_overflow`` (longer than
    ``max_sysex``, dropped whole), ``stray_eox`` (0xF7 outside SysEx), ``undefined_status``,
    ``not_a_byte`` (a value outside 0..255 handed in by a buggy caller).
    """

    def __init__(self, max_sysex: int = 4096) -> None:
        self.max_sysex = max_sysex
        self.bad: Counter[str] = Counter()
        self.bytes = 0
        self._out: list[mido.Message] = []
        self._running = 0          # last channel status, for running status
        self._msg: list[int] = []  # message in progress (status first)
        self._need = 0             # data bytes it still needs
        self._sysex: list[int] | None = None
        self._sysex_overflow = False

    def feed(self, data) -> list[mido.Message]:
        """Consume ``data`` (bytes or an iterable of ints) and return the messages completed."""
        if isinstance(data, (bytes, bytearray)):     # every item a byte: no check per item
            self.bytes += len(data)
            for byte in data:
                if byte >= 0x80:
                    self._status(byte)
                elif self._msg and self._sysex is None:   # the common case of _data, inline
                    self._msg.append(byte)
                    self._need -= 1
                    if self._need == 0:
                        self._emit(self._msg)
                        self._msg = []
                else:
                    self._data(byte)
        else:
            for byte in data:
                self.bytes += 1
                if not isinstance(byte, int) or not 0 <= byte <= 255:
                    self.bad["not_a_byte"] += 1
                elif byte < 0x80:
                    self._data(byte)
                else:
                    self._status(byte)
        out, self._out = self._out, []
        return out

    # -- bytes -----------------------------------------------------------------------------
    def _data(self, byte: int) -> None:
        if self._sysex is not None:
            if len(self._sysex) < self.max_sysex:
                self._sysex.append(byte)
            else:
                self._sysex_overflow = True
            return
        if not self._msg:
            if not self._running:
                self.bad["stray_data"] += 1
                return
            self._msg, self._need = [self._running], _CHANNEL_DATA[self._running & 0xF0]
        self._msg.append(byte)
        self._need -= 1
        if self._need == 0:
            self._emit(self._msg)
            self._msg = []

    def _status(self, byte: int) -> None:
        if byte in _UNDEFINED:
            self.bad["undefined_status"] += 1
            return
        if byte >= 0xF8:  # real-time: may sit inside any message, never disturbs it
            self._emit([byte])
            return
        if byte == SYSEX_END:
            self._end_sysex()
            return
        self._abandon()
        if byte == SYSEX_START:
            self._running = 0
            self._sysex, self._sysex_overflow = [byte], False
        elif byte >= 0xF0:  # system common: cancels running status
            self._running = 0
            self._start([byte], _COMMON_DATA[byte])
        else:
            self._running = byte
            self._start([byte], _CHANNEL_DATA[byte & 0xF0])

    # -- helpers ---------------------------------------------------------------------------
    def _start(self, msg: list[int], need: int) -> None:
        if need == 0:
            self._emit(msg)
        else:
            self._msg, self._need = msg, need

    def _abandon(self) -> None:
        """A new status arrived: whatever was in progress is incomplete junk."""
        if self._msg:
            self.bad["truncated"] += 1
            self._msg = []
        if self._sysex is not None:
            self.bad["truncated_sysex"] += 1
            self._sysex = None

    def _end_sysex(self) -> None:
        if self._sysex is None:
            self.bad["stray_eox"] += 1
            return
        if self._sysex_overflow:
            self.bad["sysex_overflow"] += 1
        else:
            self._emit(self._sysex + [SYSEX_END])
        self._sysex = None

    def _emit(self, msg: list[int]) -> None:
        try:
            self._out.append(mido.Message.from_bytes(msg))
        except (ValueError, TypeError):  # mido refusing a message we built is junk, not a crash
            self.bad["undecodable"] += 1
