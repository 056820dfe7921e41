"""A simulated slider box on a pseudo-terminal, opened by the adapter exactly like a real port.

``SliderBoxSimulator`` creates a pty pair (``os.openpty``), writes frames of its protocol on
the master side, and publishes the slave side under a stable path: a symlink (like the
/dev/serial/by-id links udev makes) that the adapter opens with pyserial as it would open
/dev/ttyACM0. ``unplug`` closes the pty, so the adapter's reads fail with EIO as they do when a
USB cable is pulled; ``replug`` makes a new pty and points the link at it.

Patterns: ``sweep`` (each slider a triangle wave, phase-shifted), ``random`` (a random walk),
``hands`` (two sliders at a time move, the others rest where they were left, as under a
performer's two hands: the firmware still sends every slider in every frame),
``script`` (a text file of frames, one line of values 0..1 per frame, looped), or none (the
caller sends frames with ``send`` / ``write``).

The pattern thread keeps its rate on a fixed schedule (frame k is due at k / rate seconds), sending
every frame that is due when it wakes, so 500 frames a second are 500, not fewer because each
wait overshoots; ``tick`` makes it wake at most once per tick (a USB serial chip sends in
packets, too), and the frames due at a wake go out in one write (one system call, not one a
frame: the simulator's thread shares the interpreter lock with the app it feeds). What happens to each frame is counted in ``counts``: ``sent`` (on the line),
``line_full`` (the pty did not take it, as a UART drops bytes with a full buffer), ``unplugged``
(no cable); bytes written are in ``bytes_sent`` (``bytes_raw`` of them by ``write``), and ``lost_in_cable`` holds the bytes still
unread in the pty when it was unplugged (gone with the cable, as on real hardware).
"""

from __future__ import annotations

import math
import os
import random
import tempfile
import threading
import time
import tty
from collections import Counter
from pathlib import Path

from puppeteer.errors import UserError
from puppeteer.inputs.serial.framed import encode

PATTERNS = ("sweep", "random", "script", "hands")


def frame_bytes(protocol: str, values: list[float], maximum: int = 1023) -> bytes:
    """One frame of ``values`` (0..1) in ``protocol`` (deej, numbers or framed)."""
    raw = [max(0, min(maximum, round(v * maximum))) for v in values]
    if protocol == "framed":
        return encode(raw)
    if protocol == "deej":
        return ("|".join(str(v) for v in raw) + "\r\n").encode()
    if protocol == "numbers":
        return (", ".join(str(v) for v in raw) + "\n").encode()
    raise UserError(f"the slider simulator speaks deej, numbers or framed, not {protocol!r}")


def load_script(path: str | Path, channels: int) -> list[list[float]]:
    frames = []
    for number, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), 1):
        line = line.split("#")[0].strip()
        if not line:
            continue
        try:
            values = [float(v) for v in line.replace(",", " ").split()]
        except ValueError:
            raise UserError(f"{path}:{number}: expected {channels} numbers 0..1") from None
        if len(values) != channels or not all(0.0 <= v <= 1.0 for v in values):
            raise UserError(f"{path}:{number}: expected {channels} numbers 0..1, got {line!r}")
        frames.append(values)
    if not frames:
        raise UserError(f"{path}: no frames")
    return frames


class SliderBoxSimulator:
    """See the module docstring. Use as a context manager, or call start/stop."""

    def __init__(self, protocol: str = "framed", channels: int = 8, pattern: str | None = "sweep",
                 rate: float = 100.0, script: str | Path | None = None, link: str | Path | None = None,
                 seed: int = 0, tick: float = 0.0) -> None:
        if pattern is not None and pattern not in PATTERNS:
            from puppeteer.errors import unknown_name  # noqa: PLC0415
            raise unknown_name("simulator pattern", pattern, PATTERNS)
        frame_bytes(protocol, [0.0] * channels)  # validates the protocol
        self.protocol, self.channels, self.pattern, self.rate = protocol, channels, pattern, rate
        self.tick = tick          # wake at most once per tick, sending every frame then due
        if pattern == "script" and script is None:
            raise UserError("simulator pattern script needs a script file")
        self.frames = load_script(script, channels) if pattern == "script" and script is not None else []
        self._dir: tempfile.TemporaryDirectory[str] | None = None
        if link:
            self.path = str(link)
        else:
            self._dir = tempfile.TemporaryDirectory(prefix="puppeteer-sim-")
            self.path = os.path.join(self._dir.name, "sliderbox")
        self._rng = random.Random(seed)
        self._values = [0.5] * channels
        self._turn = -1                                   # the "hands" pattern's current pair
        self._glides: dict[int, tuple[float, float]] = {}
        self._lock = threading.Lock()
        self._master: int | None = None
        self._slave: int | None = None
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.counts: Counter[str] = Counter()
        self.bytes_sent = 0         # everything that reached the line
        self.bytes_raw = 0          # of which written with ``write`` (junk)
        self.bytes_partial = 0      # of which the first part of a frame the line cut short

    # -- the cable ------------------------------------------------------------------------
    def plug(self) -> None:
        with self._lock:
            master, slave = os.openpty()
            tty.setraw(slave)  # no echo, no line editing before the adapter configures the port
            os.set_blocking(master, False)  # a full line drops frames, as a real UART does
            self._master, self._slave = master, slave
            tmp = self.path + ".new"
            if os.path.lexists(tmp):
                os.unlink(tmp)
            os.symlink(os.ttyname(slave), tmp)
            os.replace(tmp, self.path)

    def unplug(self) -> None:
        with self._lock:
            for fd in (self._master, self._slave):
                if fd is not None:
                    os.close(fd)
            self._master = self._slave = None
            if os.path.lexists(self.path):
                os.unlink(self.path)

    replug = plug

    @property
    def plugged(self) -> bool:
        return self._master is not None

    # -- sending --------------------------------------------------------------------------
    @property
    def sent(self) -> int:
        return self.counts["sent"]

    def write(self, data: bytes) -> str:
        """Write raw bytes (junk, a handmade frame) to the line; nothing when unplugged. Returns
        what became of them: ``sent``, ``line_full`` or ``unplugged``; the bytes that reached
        the line are counted in ``bytes_sent`` and ``bytes_raw``."""
        return self._write(data, frame=False)

    def _write(self, data: bytes, frame: bool) -> str:
        with self._lock:
            if self._master is None:
                return "unplugged"
            try:
                n = os.write(self._master, data)
            except OSError:      # BlockingIOError: the line is full
                return "line_full"
            self.bytes_sent += n
            if not frame:
                self.bytes_raw += n
            elif n < len(data):  # a pty that takes part of a frame: the rest is dropped
                self.bytes_partial += n
            return "sent" if n == len(data) else "line_full"

    def send(self, values: list[float]) -> str:
        """Send one frame of ``values``; counted in ``counts`` by what became of it."""
        fate = self._write(frame_bytes(self.protocol, values), frame=True)
        self.counts[fate] += 1
        return fate

    def send_many(self, frames: list[list[float]]) -> None:
        """Send several frames in one write (one USB packet); each counted in ``counts`` by
        what became of it: the frames the pty took whole are ``sent``, the one it cut (its
        first part in ``bytes_partial``) and those after it ``line_full``."""
        if len(frames) == 1:
            self.send(frames[0])
            return
        encoded = [frame_bytes(self.protocol, values) for values in frames]
        data = b"".join(encoded)
        with self._lock:
            if self._master is None:
                self.counts["unplugged"] += len(frames)
                return
            try:
                n = os.write(self._master, data)
            except OSError:      # BlockingIOError: the line is full
                self.counts["line_full"] += len(frames)
                return
            self.bytes_sent += n
        whole = 0
        for frame in encoded:
            if n < len(frame):
                self.bytes_partial += n
                break
            n -= len(frame)
            whole += 1
        self.counts["sent"] += whole
        self.counts["line_full"] += len(frames) - whole

    def next_values(self, step: int) -> list[float]:
        if self.pattern == "script":
            return self.frames[step % len(self.frames)]
        if self.pattern == "hands":
            return self._hands(step)
        if self.pattern == "random":
            self._values = [min(1.0, max(0.0, v + self._rng.uniform(-0.05, 0.05))) for v in self._values]
            return list(self._values)
        period = max(2, int(self.rate * 4))  # a full sweep every four seconds
        return [abs(((step + i * period // max(1, self.channels)) % period) / (period / 2) - 1.0)
                for i in range(self.channels)]

    def _hands(self, step: int) -> list[float]:
        """Two sliders move for a second (an eased glide to a new level), then the next two;
        the others hold where they were left."""
        t = step / self.rate
        turn, phase = int(t), t - int(t)
        if turn != self._turn:
            self._turn = turn
            pair = [(2 * turn + k) % self.channels for k in (0, 1)]
            self._glides = {ch: (self._values[ch], self._rng.uniform(0.05, 0.95)) for ch in pair}
        ease = 0.5 * (1.0 - math.cos(math.pi * phase))
        for ch, (origin, target) in self._glides.items():
            self._values[ch] = origin + (target - origin) * ease
        return list(self._values)

    def _run(self) -> None:
        step = 0
        start = time.monotonic()
        while not self._stop.is_set():
            due = int((time.monotonic() - start) * self.rate)
            if step < due:              # every frame due now, in one write
                self.send_many([self.next_values(k) for k in range(step, due)])
                step = due
            wake = max(start + (step + 1) / self.rate, time.monotonic() + self.tick)
            if self._stop.wait(max(0.0, wake - time.monotonic())):
                break

    def start(self) -> "SliderBoxSimulator":
        self.plug()
        if self.pattern is not None:
            self._thread = threading.Thread(target=self._run, name="sim:sliders", daemon=True)
            self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(1.0)
        self.unplug()
        if self._dir is not None:
            self._dir.cleanup()

    def __enter__(self) -> "SliderBoxSimulator":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

