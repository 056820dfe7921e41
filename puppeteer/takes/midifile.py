"""Standard MIDI Files out: a take's control events as CC automation (reading them back in is the
MIDI-file input's, ``puppeteer.inputs.midi.file``).

Writing (``write_midi``): one track per device, named after it, at 960 ticks per beat and 120
bpm (a tick is 1/1920 s). Events from MIDI controllers are written as the messages that made
them, with their raw values (CC, notes, pitch bend, aftertouch, program, NRPN/RPN as CC 99/98/6/38
followed by the RPN null), so a DAW shows each control as its own CC lane and playing the file
through the controller's mapping moves the face as the controller did. The 14-bit ``cc14`` events
are not written: the decoder derives them again from the CC pairs. Events of other controllers
(pad axes, slider boxes, OSC) get a CC each, from CC 20 up, on channel 16 of their device's
track, 0..1 as 0..127 (relative steps as 64 + step), and a text event ``puppeteer: cc:16:20 =
left_stick_x axis`` that ``read_midi`` uses to give them their names back.
"""

from __future__ import annotations

from pathlib import Path

import mido

from puppeteer.errors import UserError
from puppeteer.inputs.events import ControlEvent
from puppeteer.inputs.midi import address as midi_address
from puppeteer.inputs.midi.file import TEMPO, TICKS_PER_BEAT
from puppeteer.takes.take import Take, TakeEvent

FREE_CCS = [*range(20, 32), *range(64, 96), *range(102, 120), *range(0, 6), *range(7, 20)]


def seconds_to_ticks(t: float) -> int:
    return max(0, round(t * TICKS_PER_BEAT * 1e6 / TEMPO))


def _messages(ev: ControlEvent) -> list[mido.Message] | None:
    """The MIDI messages that decode to ``ev`` (None for events that are not from MIDI)."""
    try:
        addr = midi_address.parse(ev.control)
    except ValueError:
        return None
    if addr.channel is None:
        return None
    ch, raw = addr.channel - 1, int(round(ev.raw))
    cc = lambda n, v: mido.Message("control_change", channel=ch, control=n, value=max(0, min(127, v)))  # noqa: E731
    if addr.kind == "cc":
        return [cc(addr.number, raw)]
    if addr.kind == "cc14":
        return []
    if addr.kind == "note":
        if raw <= 0:
            return [mido.Message("note_off", channel=ch, note=addr.number, velocity=0)]
        return [mido.Message("note_on", channel=ch, note=addr.number, velocity=min(127, raw))]
    if addr.kind == "pitchbend":
        return [mido.Message("pitchwheel", channel=ch, pitch=max(-8192, min(8191, raw - 8192)))]
    if addr.kind == "aftertouch":
        return [mido.Message("aftertouch", channel=ch, value=min(127, max(0, raw)))]
    if addr.kind == "polytouch":
        return [mido.Message("polytouch", channel=ch, note=addr.number, value=min(127, max(0, raw)))]
    if addr.kind == "program":
        return [mido.Message("program_change", channel=ch, program=min(127, max(0, raw)))]
    if addr.kind in ("nrpn", "rpn"):
        sel = (99, 98) if addr.kind == "nrpn" else (101, 100)
        assert addr.number is not None          # an nrpn or rpn address always has its number
        out = [cc(sel[0], addr.number >> 7), cc(sel[1], addr.number & 127)]
        if ev.relative:
            out.append(cc(96 if ev.value > 0 else 97, raw))
        elif raw <= 127 and abs(ev.value - raw / 127.0) < 1e-9:
            out.append(cc(6, raw))                                   # a 7-bit parameter
        else:
            out += [cc(6, raw >> 7), cc(38, raw & 127)]
        return out + [cc(101, 127), cc(100, 127)]                    # deselect: CC 6/38 are plain again
    return None


def write_midi(take: Take, path: Path | str) -> int:
    """Write the take's events as a Standard MIDI File; returns the number of device tracks."""
    path = Path(path)
    if not take.events:
        kind = take.header.get("source", {}).get("kind", "take")
        raise UserError(f"the {kind} has no control events to write as MIDI (only face states)")
    mid = mido.MidiFile(type=1, ticks_per_beat=TICKS_PER_BEAT)
    conductor = mido.MidiTrack([mido.MetaMessage("track_name", name="puppeteer take", time=0),
                                mido.MetaMessage("set_tempo", tempo=TEMPO, time=0)])
    mid.tracks.append(conductor)
    devices: dict[str, list[TakeEvent]] = {}
    for e in take.events:
        devices.setdefault(e.event.device, []).append(e)
    for device, events in devices.items():
        track = mido.MidiTrack([mido.MetaMessage("track_name", name=device, time=0)])
        allocated: dict[str, int] = {}
        timed: list[tuple[int, mido.Message]] = []
        for e in events:
            msgs = _messages(e.event)
            if msgs is None:
                msgs = _other(e.event, allocated, track)
            timed += [(seconds_to_ticks(e.time), m) for m in msgs]
        timed.sort(key=lambda item: item[0])   # stable: same-time messages keep their order
        last = 0
        for tick, msg in timed:
            track.append(msg.copy(time=tick - last))
            last = tick
        mid.tracks.append(track)
    try:
        mid.save(path)
    except OSError as exc:
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None
    return len(devices)


def _other(ev: ControlEvent, allocated: dict[str, int], track: mido.MidiTrack) -> list[mido.Message]:
    """A CC of channel 16 for a control that is not MIDI (named in a text event the first time)."""
    if ev.control not in allocated:
        if len(allocated) >= len(FREE_CCS):
            return []   # more than 81 controls on one non-MIDI device: the rest are not written
        allocated[ev.control] = FREE_CCS[len(allocated)]
        kind = ev.kind + ("/relative" if ev.relative else "")
        track.insert(1, mido.MetaMessage("text", text=f"puppeteer: cc:16:{allocated[ev.control]} = "
                                                        f"{ev.control} {kind}", time=0))
    value = 64 + int(round(ev.value)) if ev.relative else int(round(ev.value * 127))
    return [mido.Message("control_change", channel=15, control=allocated[ev.control], value=max(0, min(127, value)))]
