"""MIDI Time Code: quarter-frame and full-frame messages, a sender and a reader.

A running MTC source sends four quarter-frame messages (``F1 0n``) per frame; eight of them, over
two frames, carry one timecode (frames, seconds, minutes, hours low and high nibbles, the last
with the rate code). The timecode they carry is that of the frame in which the first piece was
sent, so a receiver that has just got the eighth piece is two frames later. A full-frame SysEx
(``F0 7F 7F 01 01 hh mm ss ff F7``, the rate in the hours byte's bits 5-6) says where the
transport is when it jumps or stops. (MIDI 1.0 Detailed Specification 4.2, "MIDI Time Code".)

``MtcSender`` sends MTC for a transport on a thread of its own, paced by the monotonic clock, so
quarter frames go out evenly whatever the frame loop does; ``MtcReader`` turns received messages
into a position that runs on between pieces, and says when the source has stopped.
"""

from __future__ import annotations

import threading
import time
from typing import Callable

import mido

from puppeteer.timecode.smpte import BY_MTC_TYPE, Rate, Timecode, from_number, from_seconds

STOPPED_AFTER = 0.25      # seconds without a quarter frame: the source is stopped (well over 2 frames)


def quarter_frames(tc: Timecode) -> list[mido.Message]:
    """The eight quarter-frame messages that carry ``tc`` (pieces 0..7)."""
    values = (tc.frames & 0xF, tc.frames >> 4, tc.seconds & 0xF, tc.seconds >> 4,
              tc.minutes & 0xF, tc.minutes >> 4, tc.hours & 0xF, (tc.hours >> 4) | (tc.rate.mtc_type << 1))
    return [mido.Message("quarter_frame", frame_type=k, frame_value=v) for k, v in enumerate(values)]


def full_frame(tc: Timecode) -> mido.Message:
    """The full-frame SysEx locating a receiver at ``tc``."""
    return mido.Message("sysex", data=(0x7F, 0x7F, 0x01, 0x01, (tc.rate.mtc_type << 5) | tc.hours,
                                       tc.minutes, tc.seconds, tc.frames))


def decode_full_frame(message) -> Timecode | None:
    """The timecode of a full-frame SysEx message, None for any other message or a bad one."""
    data = tuple(getattr(message, "data", ()) or ())
    if getattr(message, "type", None) != "sysex" or len(data) != 8 or data[:4] != (0x7F, 0x7F, 0x01, 0x01):
        return None
    rate = BY_MTC_TYPE[(data[4] >> 5) & 0x3]
    hours, minutes, seconds, frames = data[4] & 0x1F, data[5], data[6], data[7]
    if hours > 23 or minutes > 59 or seconds > 59 or frames >= rate.nominal:
        return None
    return Timecode(hours, minutes, seconds, frames, rate)


class MtcReader:
    """Follows an MTC source: ``feed(message, now)`` for every received message, ``position(now)``
    the source's time (seconds since midnight), ``running(now)`` whether it is playing.

    A timecode counts once its eight pieces arrived in order (a piece out of order starts the
    assembly again, as after a dropped message); it names the frame two frames back, so the
    position is that frame's time plus two frames. Between pieces the position runs on with
    the monotonic clock; a full frame locates it and stops it.
    """

    def __init__(self) -> None:
        self._pieces: list[int | None] = [None] * 8
        self._expect = 0
        self.rate: Rate | None = None
        self._at: float | None = None          # source seconds at ...
        self._since = 0.0                      # ... this monotonic time
        self._last_quarter = -1e9
        self.timecodes = 0                     # complete timecodes assembled
        self.ignored = 0

    def feed(self, message, now: float) -> None:
        if getattr(message, "type", None) == "quarter_frame":
            self._quarter(message.frame_type, message.frame_value, now)
            return
        tc = decode_full_frame(message)
        if tc is not None:
            self.rate, self._at, self._since = tc.rate, tc.time, now
            self._last_quarter = -1e9          # located, not running
            self._expect = 0
        elif getattr(message, "type", None) == "sysex":
            self.ignored += 1

    def _quarter(self, piece: int, value: int, now: float) -> None:
        self._last_quarter = now
        if piece != self._expect:
            self._pieces = [None] * 8
            self._expect = 0
            if piece != 0:
                return
        self._pieces[piece] = value
        self._expect = (piece + 1) % 8
        if piece != 7:
            return
        if any(v is None for v in self._pieces):
            return                      # (cannot happen: pieces arrive in order from 0)
        p = [int(v or 0) for v in self._pieces]
        rate = BY_MTC_TYPE[(p[7] >> 1) & 0x3]
        hours, minutes = (p[6] | ((p[7] & 1) << 4)), (p[4] | (p[5] << 4))
        seconds, frames = (p[2] | (p[3] << 4)), (p[0] | (p[1] << 4))
        if hours > 23 or minutes > 59 or seconds > 59 or frames >= rate.nominal:
            self.ignored += 1
            return
        tc = Timecode(hours, minutes, seconds, frames, rate)
        self.rate, self._at, self._since = rate, tc.plus(2).time, now
        self.timecodes += 1

    def running(self, now: float) -> bool:
        return now - self._last_quarter < STOPPED_AFTER and self._at is not None

    def position(self, now: float) -> float | None:
        """Seconds since midnight the source is at now (None before any timecode)."""
        if self._at is None:
            return None
        return self._at + (now - self._since if self.running(now) else 0.0)

    def timecode(self, now: float) -> Timecode | None:
        position = self.position(now)
        return None if position is None or self.rate is None else from_seconds(position, self.rate)


class MtcSender:
    """Sends MTC for a transport to ``port`` (an object with ``send``) on a thread of its own.

    ``where()`` returns (seconds since midnight of the take's current position, playing); the
    sender reads it each quarter frame. While playing it sends quarter frames at four per frame;
    when the position jumps (a seek, a loop) or playing stops it sends a full frame, as a tape
    machine's MTC output does.
    """

    def __init__(self, port, rate: Rate, where: Callable[[], tuple[float, bool]],
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.port, self.rate, self.where, self.clock = port, rate, where, clock
        self.sent = 0
        self.errors = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="mtc-out", daemon=True)

    def start(self) -> "MtcSender":
        self._thread.start()
        return self

    def _send(self, message) -> None:
        try:
            self.port.send(message)
            self.sent += 1
        except Exception:  # noqa: BLE001  a port that went away raises its backend's error: count it, keep the show going
            self.errors += 1

    def step(self, state: dict) -> float:
        """Send what is due now; returns the seconds until the next quarter frame."""
        seconds, playing = self.where()
        quarter = 1.0 / (4.0 * self.rate.fps)
        if not playing:
            if state.get("playing", True) or state.get("located") != round(seconds, 3):
                self._send(full_frame(from_seconds(seconds, self.rate)))
                state.update(playing=False, located=round(seconds, 3), pieces=None)
            return quarter
        frame = int(seconds * self.rate.fps + 1e-6)
        pieces = state.get("pieces")
        expected = state.get("next_frame")
        jumped = expected is not None and abs(frame - expected) > 2
        if not state.get("playing") or jumped:
            self._send(full_frame(from_number(frame, self.rate)))
            pieces = None
        if pieces is None or state.get("piece", 0) == 8:
            pieces = quarter_frames(from_number(frame, self.rate))     # a new set, from the current frame
            state["piece"] = 0
            state["next_frame"] = frame + 2
        self._send(pieces[state["piece"]])
        state["piece"] += 1
        state.update(playing=True, pieces=pieces, located=None)
        return quarter

    def _run(self) -> None:
        state: dict = {}
        deadline = self.clock()
        while not self._stop.is_set():
            deadline += self.step(state)
            delay = deadline - self.clock()
            if delay > 0:
                self._stop.wait(delay)
            else:
                deadline = self.clock()        # late (the machine paused): no burst to catch up

    def close(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=1.0)
