"""Standard MIDI Files in: a .mid file as the control events a live controller would have sent.

``read_midi``: every track's messages, at their times through the file's tempo map, decoded by
the real MIDI decoder (``MidiDecoder``) into the ControlEvents a live controller of that name
would have sent. ``tracks`` gives each track's messages on their schedule and ``midi_steps``
their raw bytes, for ``midifile:`` input sources (``filesource.py``) that play a file down the
simulated MIDI wire into the real adapter. Text events ``puppeteer: cc:16:20 = left_stick_x
axis`` (written by ``puppeteer.takes.midifile.write_midi`` for controls that are not MIDI) give
those controls their names back.
"""

from __future__ import annotations

import bisect
import re
from collections import Counter
from pathlib import Path

import mido

from puppeteer.errors import UserError
from puppeteer.inputs.events import ControlEvent
from puppeteer.inputs.midi.decode import MidiDecoder

TICKS_PER_BEAT = 960
TEMPO = 500000                      # microseconds per beat: 120 bpm
NAME_TEXT = re.compile(r"^puppeteer: (cc:\d+:\d+) = (.*) (\S+)$")
MAX_TRACKS = 1024                   # a file with more is not a controller's performance
MAX_SECONDS = 24 * 3600.0           # the limit of a take (takes/format.py): a day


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
