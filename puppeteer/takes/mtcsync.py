"""A take in step with a DAW through MIDI Time Code: ``play --mtc-out`` and ``--chase-mtc``.

``MtcOut`` lets a DAW (or any MTC slave) follow the take: a frame hook samples the transport each
frame (take position, playing, speed) and an ``MtcSender`` thread sends quarter frames from that
sample, run on by the monotonic clock, so the messages go out evenly at four per timecode frame
whatever the frame rate. The timecode is the take's start timecode (``Take.timecode``; midnight
for a take without one) plus the take position.

``MtcChase`` makes the take follow a DAW: an ``MtcReader`` fed by an input port's callback, and
a per-frame callback that moves the transport to the DAW's position minus the take's start
timecode, plays while the DAW's quarter frames come and stops (located) when they stop. Small
differences are left alone (the two clocks run at the same rate); a jump of more than a frame
and a half is a seek.
"""

from __future__ import annotations

import threading
import time

from puppeteer.timecode.mtc import MtcReader, MtcSender
from puppeteer.timecode.smpte import Rate, from_seconds, time_of_day

RESYNC_FRAMES = 1.5


class MtcOut:
    """Frame hook sending MTC for ``transport`` to ``port`` (a mido output port)."""

    def __init__(self, port, rate: Rate, transport, loop_time, start: float = 0.0) -> None:
        self.port, self.rate, self.transport, self.loop_time, self.start = port, rate, transport, loop_time, start
        self._lock = threading.Lock()
        self._sample = (start, False, 1.0, time.monotonic())
        self.sender = MtcSender(port, rate, self.where).start()

    def on_frame(self, frame) -> None:
        now = self.loop_time()
        transport = self.transport
        playing = transport.playing and not transport.finished(now)
        sample = (self.start + transport.position(now), playing, transport.speed, time.monotonic())
        with self._lock:
            self._sample = sample

    def where(self) -> tuple[float, bool]:
        """(seconds since midnight, playing) now, from the last frame's sample."""
        with self._lock:
            seconds, playing, speed, at = self._sample
        if playing and speed > 0:
            seconds += (time.monotonic() - at) * speed
        return seconds, playing and speed > 0          # MTC runs forwards only: reverse play is located

    def close(self) -> None:
        self.sender.close()
        try:
            self.port.close()
        except Exception:  # noqa: BLE001  a port that went away already raises whatever its backend raises
            pass


class MtcChase:
    """Moves ``transport`` to the MTC a DAW sends (``feed`` is the input port's callback).

    A state source placed before the take player (it sets no control, only the transport the
    player reads), so the frame it moves shows the DAW's position; it closes ``port`` with the
    loop."""

    def __init__(self, transport, loop_time, rate_hint: Rate, start: float = 0.0) -> None:
        self.transport, self.loop_time, self.start = transport, loop_time, start
        self.reader = MtcReader()
        self.rate_hint = rate_hint
        self.seeks = 0
        self.port = None

    def apply(self, time: float, state) -> None:
        self.step()

    def close(self) -> None:
        if self.port is not None:
            self.port.close()

    def feed(self, message) -> None:
        self.reader.feed(message, time.monotonic())

    def step(self) -> None:
        mono = time.monotonic()
        position = self.reader.position(mono)
        if position is None:
            return
        now = self.loop_time()
        transport = self.transport
        target = position - self.start
        running = self.reader.running(mono)
        fps = (self.reader.rate or self.rate_hint).fps
        if running and not transport.playing:
            transport.seek(target, now)
            transport.play(now)
            self.seeks += 1
        elif not running and transport.playing:
            transport.pause(now)
            transport.seek(target, now)
            self.seeks += 1
        elif abs(transport.position(now) - transport._fold(target)) > RESYNC_FRAMES / fps:
            transport.seek(target, now)
            self.seeks += 1


class RecordTimecode:
    """The header timecode of a recorded take: chased from MTC on ``port`` when given (waiting up
    to ``wait`` seconds for the DAW's first timecode), else the wall clock, at ``rate``.

    Called by the recorder when a take starts (``TakeRecorder(timecode=...)``); ``note`` says
    what it fell back to, once."""

    def __init__(self, rate: Rate, port_name: str | None = None, wait: float = 2.0, open_input=None) -> None:
        self.rate, self.port_name, self.wait = rate, port_name, wait
        self.reader = MtcReader()
        self.port = None
        self.note = ""
        if port_name is not None:
            self.port = open_input(port_name, lambda message: self.reader.feed(message, time.monotonic()))

    def __call__(self) -> dict:
        if self.port is not None:
            deadline = time.monotonic() + self.wait
            while self.reader.position(time.monotonic()) is None and time.monotonic() < deadline:
                time.sleep(0.005)
            tc = self.reader.timecode(time.monotonic())
            if tc is not None:
                return {"timecode": str(tc), "timecode_rate": tc.rate.name,
                        "timecode_source": f"mtc:{self.port_name}"}
            self.note = f"no MIDI Time Code on {self.port_name!r} within {self.wait:g} s: timecode from the wall clock"
        return {"timecode": str(from_seconds(time_of_day(time.time()), self.rate)), "timecode_rate": self.rate.name,
                "timecode_source": "wall clock"}

    def close(self) -> None:
        if self.port is not None:
            self.port.close()
