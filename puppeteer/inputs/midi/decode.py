"""mido Messages to ControlEvents: 14-bit CC pairs, NRPN/RPN, pitch bend, notes, aftertouch.

One decoder per port, because 14-bit pairs and NRPN parameter selection are state carried between
messages of one device. The rules, from the MIDI 1.0 specification:

- CC n (0..31) is the MSB of a 14-bit value whose LSB is CC n+32. A pair is recognised when the
  LSB arrives right after its MSB (within ``pair_window``); from then on that control also emits
  ``cc14:<ch>:<n>`` events. An MSB waits up to ``pair_window`` for its LSB and is then emitted
  alone with the LSB taken as 0 (the spec's rule); a lone LSB later refines the stored MSB. The
  7-bit ``cc`` events are emitted immediately in every case, so 7-bit mappings never wait.
- NRPN (CC 99/98) and RPN (CC 101/100) select a parameter; data entry CC 6 (MSB) and 38 (LSB)
  set its value, CC 96/97 step it (emitted as relative events of +1/-1). RPN 127/127 deselects.
  While a parameter is selected those CCs belong to it and are not emitted as plain CCs. A
  parameter that has never received an LSB is treated as 7-bit (MSB/127), so 7-bit NRPN devices
  reach full scale.
- Clock, active sensing, start/stop, song position, SysEx and the rest of the system messages
  are counted in ``ignored`` and produce nothing. With no parameter selected, CC 6 and 38 are
  ordinary controls (the nanoKONTROL2's seventh fader is CC 6).
"""

from __future__ import annotations

from collections import Counter

import mido

from puppeteer.inputs.events import ControlEvent
from puppeteer.inputs.midi.address import address

_SELECT = {99: ("nrpn", 1), 98: ("nrpn", 0), 101: ("rpn", 1), 100: ("rpn", 0)}
_DATA_MSB, _DATA_LSB, _INC, _DEC = 6, 38, 96, 97
_14 = 16383.0


class MidiDecoder:
    """Decode the messages of one port; ``device`` names it in every event."""

    pair_window = 0.004  # seconds an MSB waits for its LSB

    def __init__(self, device: str) -> None:
        self.device = device
        self.ignored: Counter[str] = Counter()
        self.bad: Counter[str] = Counter()
        self._msb: dict[tuple[int, int], int] = {}          # (ch, cc) -> last MSB
        self._paired: set[tuple[int, int]] = set()
        self._pending: dict[int, tuple[int, float]] = {}     # ch -> (cc, time) MSB awaiting LSB
        self._param: dict[int, list] = {}                    # ch -> [kind, msb, lsb]
        self._data: dict[tuple[str, int, int], int] = {}     # (kind, ch, param) -> data MSB
        self._fine: set[tuple[str, int, int]] = set()        # params that have sent an LSB
        self._data_pending: dict[int, tuple[tuple[str, int, int], float]] = {}
        self._recent: tuple[int, int, float] | None = None   # last unpaired MSB (ch, cc, time)

    # -- public ----------------------------------------------------------------------------
    def decode(self, msg: mido.Message, now: float) -> list[ControlEvent]:
        kind = msg.type
        if kind == "control_change":
            return self._cc(msg.channel, msg.control, msg.value, now)
        if kind in ("note_on", "note_off"):
            vel = msg.velocity if kind == "note_on" else 0
            return [ControlEvent(self.device, address("note", msg.channel, msg.note), vel,
                                 vel / 127.0, now, "note", velocity=vel / 127.0)]
        if kind == "pitchwheel":
            raw = msg.pitch + 8192
            return [ControlEvent(self.device, address("pitchbend", msg.channel), raw, raw / _14, now,
                                 "pitchbend")]
        if kind == "aftertouch":
            return [ControlEvent(self.device, address("aftertouch", msg.channel), msg.value,
                                 msg.value / 127.0, now, "aftertouch")]
        if kind == "polytouch":
            return [ControlEvent(self.device, address("polytouch", msg.channel, msg.note), msg.value,
                                 msg.value / 127.0, now, "aftertouch")]
        if kind == "program_change":
            return [ControlEvent(self.device, address("program", msg.channel), msg.program,
                                 msg.program / 127.0, now, "program")]
        self.ignored[kind] += 1
        return []

    def next_deadline(self) -> float | None:
        """When the oldest waiting MSB must be flushed (None when nothing waits)."""
        times = [t for _, t in self._pending.values()] + [t for _, t in self._data_pending.values()]
        return min(times) + self.pair_window if times else None

    def flush(self, now: float, force: bool = False) -> list[ControlEvent]:
        """Emit MSBs whose LSB did not come within ``pair_window`` (all of them if ``force``),
        stamped with the time the MSB arrived."""
        out: list[ControlEvent] = []
        for ch, (cc, t) in list(self._pending.items()):
            if force or now - t >= self.pair_window:
                del self._pending[ch]
                out.append(self._cc14(ch, cc, self._msb[(ch, cc)] << 7, t))  # stamped on arrival
        for ch, (key, t) in list(self._data_pending.items()):
            if force or now - t >= self.pair_window:
                del self._data_pending[ch]
                out.append(self._param_event(key, self._data[key], None, t))
        return out

    # -- control change --------------------------------------------------------------------
    def _cc(self, ch: int, cc: int, value: int, now: float) -> list[ControlEvent]:
        out = self.flush(now)
        if cc in _SELECT:
            self._select(ch, cc, value)
            return out
        if ch in self._param and cc in (_DATA_MSB, _DATA_LSB, _INC, _DEC):
            return out + self._data_entry(ch, cc, value, now)
        out.append(ControlEvent(self.device, address("cc", ch, cc), value, value / 127.0, now, "cc"))
        if cc < 32:
            prev = self._pending.pop(ch, None)
            if prev and prev[0] != cc:  # another control's MSB is not getting its LSB
                out.append(self._cc14(ch, prev[0], self._msb[(ch, prev[0])] << 7, now))
            self._msb[(ch, cc)] = value
            if (ch, cc) in self._paired:
                self._pending[ch] = (cc, now)
            else:  # maybe the first half of a pair: remember briefly, emit nothing yet
                self._recent = (ch, cc, now)
        elif cc < 64:
            out.extend(self._lsb(ch, cc - 32, value, now))
        return out

    def _lsb(self, ch: int, msb_cc: int, value: int, now: float) -> list[ControlEvent]:
        key = (ch, msb_cc)
        pending = self._pending.get(ch)
        if pending and pending[0] == msb_cc:
            del self._pending[ch]
        elif key not in self._paired:
            recent = self._recent
            if not (recent and recent[:2] == key and now - recent[2] <= self.pair_window):
                return []  # an ordinary 7-bit CC 32..63
            self._paired.add(key)
        return [self._cc14(ch, msb_cc, (self._msb[key] << 7) | value, now)]

    def _cc14(self, ch: int, cc: int, raw: int, now: float) -> ControlEvent:
        return ControlEvent(self.device, address("cc14", ch, cc), raw, raw / _14, now, "cc")

    # -- NRPN / RPN ------------------------------------------------------------------------
    def _select(self, ch: int, cc: int, value: int) -> None:
        kind, half = _SELECT[cc]
        sel = self._param.get(ch)
        if sel is None or sel[0] != kind:
            sel = [kind, 0, 0]
        sel[2 - half] = value  # half 1 = MSB at index 1, half 0 = LSB at index 2
        if kind == "rpn" and sel[1] == 127 and sel[2] == 127:
            self._param.pop(ch, None)  # the RPN null: deselect
            self._data_pending.pop(ch, None)
            return
        self._param[ch] = sel

    def _data_entry(self, ch: int, cc: int, value: int, now: float) -> list[ControlEvent]:
        kind, msb, lsb = self._param[ch]
        key = (kind, ch, (msb << 7) | lsb)
        if cc in (_INC, _DEC):
            step = 1 if cc == _INC else -1
            return [ControlEvent(self.device, address(kind, ch, key[2]), value, float(step), now,
                                 kind, relative=True)]
        if cc == _DATA_MSB:
            self._data[key] = value
            self._data_pending[ch] = (key, now)
            return []
        # LSB: completes a pending MSB, or refines the stored one
        pending = self._data_pending.pop(ch, None)
        if pending is None and key not in self._data:
            self.bad["data_lsb_without_msb"] += 1
            return []
        self._fine.add(key)
        return [self._param_event(key, self._data[key], value, now)]

    def _param_event(self, key: tuple[str, int, int], msb: int, lsb: int | None,
                     now: float) -> ControlEvent:
        kind, ch, param = key
        if lsb is None and key not in self._fine:
            raw, value = msb, msb / 127.0  # a 7-bit parameter
        else:
            raw = (msb << 7) | (lsb or 0)
            value = raw / _14
        return ControlEvent(self.device, address(kind, ch, param), raw, value, now, kind)
