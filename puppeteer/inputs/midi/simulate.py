"""Play a simulated controller: patterns and scripts that drive a SimDevice with raw bytes.

For users without hardware (``puppeteer simulate nanokontrol2``, ``sim:`` URLs) and for demos.
A pattern is a generator of ``(seconds from start, bytes)``; the Player sends each item at its
time on the simulated device's wire, from where it takes exactly the path a real device's bytes
take: ByteStream, mido's parser, the adapter, the decoder, the mapping engine.

- ``sweep``: every fader and knob moves in a slow cosine, each with its own phase, and the
  buttons are pressed in turn.
- ``random``: random walks on random controls and random button strikes (seeded).
- ``script``: a text file, one step per line: ``<seconds> <control> <value>`` with a profile
  control name or address and a value 0..1, or ``<seconds> <hex bytes>`` for raw bytes
  (``0.5 B0 00 7F``). ``#`` starts a comment.
"""

from __future__ import annotations

import math
import random
import threading
import time
from pathlib import Path
from typing import Callable, Iterable, Iterator

from puppeteer.errors import UserError
from puppeteer.inputs.midi.encode import value_bytes
from puppeteer.inputs.profiles import Profile

PATTERNS = ("sweep", "random", "script")
Step = tuple[float, bytes]
PACKET_LIMIT = 64       # steps sent together at most


def _bytes(profile: Profile, control: str, value: float) -> bytes:
    spec = profile.controls.get(control)
    address = profile.address_of(control)
    button = bool(spec and spec.type == "button")
    return value_bytes(address, value, spec.on if spec else 127, spec.off if spec else 0, button)


def sweep(profile: Profile, rate: float = 50.0, period: float = 4.0) -> Iterator[Step]:
    moving = [c for c in profile.controls.values() if c.type in ("fader", "knob", "wheel", "axis")]
    buttons = [c for c in profile.controls.values() if c.type in ("button", "pad")]
    last: dict[str, int] = {}
    tick = 0
    while True:
        t = tick / rate
        for i, c in enumerate(moving):
            value = 0.5 - 0.5 * math.cos(2.0 * math.pi * (t / period + i / max(1, len(moving))))
            q = round(value * 127)
            if last.get(c.name) != q:
                last[c.name] = q
                yield t, _bytes(profile, c.name, q / 127.0)
        if buttons and tick % int(rate * period / 2) == 0:
            b = buttons[(tick // int(rate * period / 2)) % len(buttons)]
            yield t, _bytes(profile, b.name, 1.0)
            yield t + 0.1, _bytes(profile, b.name, 0.0)
        tick += 1


def random_walk(profile: Profile, rate: float = 50.0, seed: int | None = None) -> Iterator[Step]:
    rng = random.Random(seed)
    moving = [c for c in profile.controls.values() if c.type in ("fader", "knob", "wheel", "axis")]
    buttons = [c for c in profile.controls.values() if c.type in ("button", "pad")]
    level = {c.name: rng.random() for c in moving}
    tick = 0
    while True:
        t = tick / rate
        if moving:
            c = rng.choice(moving)
            level[c.name] = min(1.0, max(0.0, level[c.name] + rng.gauss(0.0, 0.08)))
            yield t, _bytes(profile, c.name, level[c.name])
        if buttons and rng.random() < 2.0 / rate:
            b = rng.choice(buttons)
            yield t, _bytes(profile, b.name, rng.uniform(0.5, 1.0))
            yield t + 0.08, _bytes(profile, b.name, 0.0)
        tick += 1


def script(path: Path | str, profile: Profile) -> list[Step]:
    """Parse a script file; UserError with file and line for anything malformed."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise UserError(f"{path}: cannot read script ({exc.strerror or exc})") from None
    steps: list[Step] = []
    for n, line in enumerate(lines, 1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        try:
            at = float(words[0])
            if all(len(w) == 2 for w in words[1:]) and len(words) > 1 and not _is_control(words, profile):
                data = bytes(int(w, 16) for w in words[1:])
            elif len(words) == 3:
                data = _bytes(profile, words[1], float(words[2]))
            else:
                raise ValueError("expected '<seconds> <control> <value>' or '<seconds> <hex bytes>'")
        except UserError as exc:
            raise UserError(f"{path}:{n}: {exc}") from None
        except ValueError as exc:
            raise UserError(f"{path}:{n}: {exc}") from None
        steps.append((at, data))
    return sorted(steps, key=lambda s: s[0])


def _is_control(words: list[str], profile: Profile) -> bool:
    return len(words) == 3 and words[1] in profile.controls


def pattern(name: str, profile: Profile, script_path: str | None = None, rate: float = 50.0,
            seed: int | None = None, period: float = 4.0) -> Iterable[Step]:
    if name == "sweep":
        return sweep(profile, rate, period)
    if name == "random":
        return random_walk(profile, rate, seed)
    if name == "script":
        if not script_path:
            raise UserError("pattern script needs a file: --pattern script FILE")
        return script(script_path, profile)
    raise UserError(f"unknown pattern {name!r}; valid: {', '.join(PATTERNS)}")


class Player:
    """Sends the steps of a pattern to a SimDevice on their schedule, on its own thread.

    With ``tick`` set, a step due within ``tick`` seconds is sent at once instead of waited
    for, so a fast pattern (1,000 messages a second) wakes the thread once a tick, not once a
    message, and the steps sent together go in one packet, as a USB-MIDI device sends what it
    has once per polling interval.
    """

    def __init__(self, device, steps: Iterable[Step], ready: Callable[[], bool] = lambda: True,
                 speed: float = 1.0, tick: float = 0.0) -> None:
        self.device, self.steps, self.ready, self.speed = device, steps, ready, speed
        self.tick = tick      # steps due within this many seconds go out together (USB-MIDI packets)
        self.sent = 0
        self.done = threading.Event()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="sim-player", daemon=True)

    def start(self) -> "Player":
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(1.0)

    def _run(self) -> None:
        while not self.ready() and not self._stop.is_set():
            self._stop.wait(0.01)
        start = time.monotonic()
        packet: list[bytes] = []
        for at, data in self.steps:
            delay = start + at / self.speed - time.monotonic()
            if delay > self.tick:
                self._send(packet)
                if self._stop.wait(delay):
                    break
            if self._stop.is_set():
                break
            packet.append(data)
            if len(packet) >= PACKET_LIMIT:      # catching up after a stall: no packet grows unbounded
                self._send(packet)
        else:
            self._send(packet)
        self.done.set()

    def _send(self, packet: list[bytes]) -> None:
        """The steps due within a tick as one packet (one call into the device), as a USB-MIDI
        device sends what it has once per polling interval."""
        if packet:
            self.device.send_bytes(b"".join(packet))
            self.sent += len(packet)
            packet.clear()
