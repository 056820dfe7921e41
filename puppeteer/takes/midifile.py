"""Standard MIDI Files: a take's control events out as CC automation, and .mid files back in.

Writing (``write_midi``): one track per device, named after it, at 960 ticks per beat and 120
bpm (a tick is 1/1920 s). Events from MIDI controllers are written as the messages that made
them, with their raw values (CC, notes, pitch bend, aftertouch, program, NRPN/RPN as CC 99/98/6/38
followed by the RPN null), so a DAW shows each control as its own CC lane and playing the file
through the controller's mapping moves the face as the controller did. The 14-bit ``cc14`` events
are not written: the decoder derives them again from the CC pairs. Events of other controllers
(pad axes, slider boxes, OSC) get a CC each, from CC 20 up, on channel 16 of their device's
track, 0..1 as 0..127 (relative steps as 64 + step), and a text event ``puppeteer: cc:16:20 =
left_stick_x axis`` that ``read_midi`` uses to give them their names back.

Reading (``read_midi``): every track's messages, at their times through the file's tempo map,
decoded by the real MIDI decoder (``MidiDecoder``) into the ControlEvents a live controller of
that name would have sent. ``midi_steps`` gives the raw bytes per track on their schedule, for
``midifile:`` input sources that play a file down the simulated MIDI wire into the real adapter.
"""

from __future__ import annotations

import bisect
import re
from collections import Counter
from pathlib import Path

import mido

from puppeteer.errors import UserError
from puppeteer.inputs.events import ControlEvent
from puppeteer.inputs.midi import address as midi_address
from puppeteer.inputs.midi.decode import MidiDecoder
from puppeteer.takes.take import Take, TakeEvent

TICKS_PER_BEAT = 960
TEMPO = 500000                      # microseconds per beat: 120 bpm
FREE_CCS = [*range(20, 32), *range(64, 96), *range(102, 120), *range(0, 6), *range(7, 20)]
NAME_TEXT = re.compile(r"^puppeteer: (cc:\d+:\d+) = (.*) (\S+)$")
MAX_TRACKS = 1024                   # a file with more is not a controller's performance
MAX_SECONDS = 24 * 3600.0           # the limit of a take (takes/format.py): a day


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


def _load(path: Path) -> mido.MidiFile:
    try:
        return mido.MidiFile(path)
    except OSError as exc:
        if exc.errno is None:   # mido raises a bare IOError for a file without an MThd chunk
            raise UserError(f"{path}: not a Standard MIDI File ({exc})") from None
        raise UserError(f"cannot read MIDI file {path}: {exc.strerror or exc}") from None
    except (ValueError, EOFError, KeyError, IndexError) as exc:
        raise UserError(f"{path}: not a Standard MIDI File ({exc})") from None


def _checked(mid: mido.MidiFile, path: Path) -> mido.MidiFile:
    """The file, or UserError naming the limit it breaks (division, track count)."""
    if not 1 <= mid.ticks_per_beat < 0x8000:
        raise UserError(f"{path}: MIDI division {mid.ticks_per_beat} is not 1..32767 ticks per beat "
                        "(0 is undefined; SMPTE time division is not supported)")
    if len(mid.tracks) > MAX_TRACKS:
        raise UserError(f"{path}: {len(mid.tracks)} tracks, more than {MAX_TRACKS} (the limit)")
    return mid


def _tempo_map(mid: mido.MidiFile) -> list[tuple[int, int]]:
    changes = []
    for track in mid.tracks:
        tick = 0
        for msg in track:
            tick += msg.time
            if msg.type == "set_tempo":
                changes.append((tick, msg.tempo))
    return sorted(changes) or [(0, TEMPO)]


class TempoMap:
    """Ticks to seconds through a file's tempo changes, by bisection: the seconds at each change
    are summed once, so converting every message is linear in the file (walking the changes for
    each message was quadratic: 16,000 tempo changes took 39 s)."""

    def __init__(self, tempos: list[tuple[int, int]], tpb: int) -> None:
        self.tpb = tpb
        self.ticks, self.tempos, self.seconds = [0], [TEMPO], [0.0]
        for at, new in tempos:
            elapsed = self.seconds[-1] + (at - self.ticks[-1]) * self.tempos[-1] / tpb / 1e6
            if at == self.ticks[-1]:
                self.tempos[-1] = new          # a later change at the same tick wins
                continue
            self.ticks.append(at)
            self.tempos.append(new)
            self.seconds.append(elapsed)

    def __call__(self, tick: int) -> float:
        i = bisect.bisect_left(self.ticks, tick) - 1   # the last change strictly before ``tick``
        i = max(i, 0)
        return self.seconds[i] + (tick - self.ticks[i]) * self.tempos[i] / self.tpb / 1e6


def tracks(path: Path | str, port: str | None = None) -> list[tuple[str, list[tuple[float, mido.Message]], dict]]:
    """(device name, [(seconds, message)], names of allocated CCs) for each track with channel messages."""
    path = Path(path)
    mid = _checked(_load(path), path)
    seconds = TempoMap(_tempo_map(mid), mid.ticks_per_beat)
    out: list = []
    used: Counter[str] = Counter()
    for n, track in enumerate(mid.tracks):
        tick, name, names, msgs = 0, None, {}, []
        for msg in track:
            tick += msg.time
            if msg.type == "track_name" and name is None:
                name = msg.name.strip()
            elif msg.type == "text" and (m := NAME_TEXT.match(msg.text)):
                names[m.group(1)] = (m.group(2), m.group(3))
            elif not msg.is_meta and msg.type != "sysex":
                t = seconds(tick)
                if t > MAX_SECONDS:
                    raise UserError(f"{path}: track {n} has a message at {t:.0f} s, later than a take may "
                                    f"last ({MAX_SECONDS:.0f} s, a day)")
                msgs.append((t, msg))
        if not msgs:
            continue
        device = port or name or f"{path.stem} track {n}"
        if not port:
            used[device] += 1
            if used[device] > 1:          # the same name again: numbered, in one step
                device = f"{device} ({used[device]})"
                used[device] += 1
        out.append((device, msgs, names))
    return out


def read_midi(path: Path | str, port: str | None = None) -> list[ControlEvent]:
    """The ControlEvents a live controller would have sent playing the file, in time order.

    ``port`` names the device of every track (to match a mapping's device selector); by default
    each track's name is its device's.
    """
    events: list[ControlEvent] = []
    for device, msgs, names in tracks(path, port):
        decoder = MidiDecoder(device)
        for t, msg in msgs:
            events += [_renamed(ev, names) for ev in decoder.decode(msg, t)]
        events += [_renamed(ev, names) for ev in decoder.flush(float("inf"), force=True)]
    events.sort(key=lambda e: e.timestamp)
    return events


def _renamed(ev: ControlEvent, names: dict) -> ControlEvent:
    if ev.control not in names:
        return ev
    control, kind = names[ev.control]
    kind, _, relative = kind.partition("/")
    value = float(ev.raw - 64) if relative else ev.raw / 127.0
    return ControlEvent(ev.device, control, value, value, ev.timestamp, kind, bool(relative),
                        value if kind in ("button", "note") else 0.0)


def midi_steps(msgs: list[tuple[float, mido.Message]]) -> list[tuple[float, bytes]]:
    """(seconds, raw bytes) for the simulated wire (``puppeteer.inputs.midi.simulate.Player``)."""
    return [(t, bytes(msg.bytes())) for t, msg in msgs]
