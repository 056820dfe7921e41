"""The automatic blink: a clock-driven source of the ``blink`` control, seeded and reproducible.

A face that never blinks looks dead; one that blinks like a metronome looks mechanical. A
``Blinker`` draws each interval between blink starts from a gamma distribution above a minimum
(mean 60 / rate seconds) and each blink's closing, hold and opening times uniformly from the
ranges of ``configs/face/blink.toml`` (published figures for adults at rest), and turns them into
a level over time: the lid closes with an ease-in-out (``smoothstep``), stays shut for the hold,
and opens again more slowly.

The caller owns the clock: ``level(now)`` takes the time in seconds (non-decreasing; an earlier
time is read as the latest one seen), so a frame loop passes its frame time, an export passes
frame numbers over the frame rate, and a test feeds a list of times without sleeping. Every
random draw comes from one ``numpy.random.Generator`` seeded at construction, in the order the
blinks happen, so the same seed and the same sequence of calls give the same levels.

A performer can switch the automatic blinking off and on (``set_auto``; a blink under way
finishes) and trigger a blink (``trigger``; ignored while the lid is closing or shut, and taken
from the current level while it is opening, so a double blink never jumps). The next automatic
blink is drawn anew from a trigger or a switch-on. The level is meant for the ``blink`` control,
which closes both lids together with each eye's palpebralis by max (``puppeteer.face.eyelids``);
``drive`` gives a copy of a face state with the performer's own blink level combined by max.

A mapping reaches the blinker through the app action ``blink`` (``puppeteer.mapping``): register
``blinker.action`` with ``MappingEngine.on_action("blink", ...)``; a button bound to ``blink``
triggers a blink, ``blink:toggle``, ``blink:on`` and ``blink:off`` switch the automatic blinking.
The event's timestamp (``time.monotonic``) is the clock, so the app must read ``level`` on the
same clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from puppeteer import configfile, resources
from puppeteer.errors import unknown_name
from puppeteer.face.controls import FaceState

ACTIONS = ("trigger", "toggle", "on", "off")   # arguments of the app action "blink"


@dataclass(frozen=True)
class BlinkTiming:
    """Rate (per minute), minimum interval, gamma shape, and (low, high) phase durations (s)."""

    rate: float = 17.0
    min_interval: float = 0.8
    interval_shape: float = 2.0
    close: tuple[float, float] = (0.10, 0.15)
    hold: tuple[float, float] = (0.0, 0.03)
    open: tuple[float, float] = (0.15, 0.25)

    @property
    def mean_interval(self) -> float:
        return 60.0 / self.rate


NUMBERS = (("rate", 0.5, 120.0), ("min_interval", 0.0, 60.0), ("interval_shape", 0.2, 100.0))
RANGES = ("close", "hold", "open")


def _range(table: configfile.Table, key: str) -> tuple[float, float]:
    low, high = table.numbers(key, 2, 0.0, 5.0)
    if not low <= high:
        raise table.error(key, f"expected [low, high] seconds with low <= high, got {[low, high]}")
    return low, high


def load_timing(path: Path | None = None) -> BlinkTiming:
    """Read and check a blink.toml (default: configs/face/blink.toml)."""
    path = resources.config_path("face", "blink.toml") if path is None else Path(path)
    doc = configfile.read(path, "blink file")
    top = doc.root
    top.check_keys([k for k, _, _ in NUMBERS] + list(RANGES), required=[k for k, _, _ in NUMBERS] + list(RANGES))
    numbers: dict[str, Any] = {key: top.number(key, low, high) for key, low, high in NUMBERS}
    ranges: dict[str, Any] = {k: _range(top, k) for k in RANGES}
    timing = BlinkTiming(**numbers, **ranges)
    longest = timing.close[1] + timing.hold[1] + timing.open[1]
    if not longest < timing.min_interval < timing.mean_interval:
        raise doc.error(("min_interval",), f"need the longest blink ({longest:g} s) < min_interval "
                        f"({timing.min_interval:g} s) < 60 / rate ({timing.mean_interval:g} s)")
    return timing


@cache
def default_timing() -> BlinkTiming:
    return load_timing()


def smoothstep(x: float) -> float:
    x = min(1.0, max(0.0, x))
    return x * x * (3.0 - 2.0 * x)


@dataclass(frozen=True)
class Blink:
    """One blink: start time, phase durations, and the level it starts closing from."""

    start: float
    close: float
    hold: float
    open: float
    origin: float = 0.0

    @property
    def end(self) -> float:
        return self.start + self.close + self.hold + self.open

    @property
    def shut(self) -> float:
        """When the opening starts."""
        return self.start + self.close + self.hold

    def level(self, t: float) -> float:
        if t < self.start or t >= self.end:
            return 0.0
        if t < self.start + self.close:
            return self.origin + (1.0 - self.origin) * smoothstep((t - self.start) / self.close)
        if t < self.shut:
            return 1.0
        return 1.0 - smoothstep((t - self.shut) / self.open)


class Blinker:
    """Automatic and triggered blinks on the caller's clock (see the module docstring).

    Args:
        seed: seeds the random generator; the same seed and calls give the same levels.
        timing: rates and durations (default from configs/face/blink.toml).
        auto: whether automatic blinks run from the start.
        start: the clock's time at construction (the first interval counts from here).
    """

    def __init__(self, seed: int = 0, timing: BlinkTiming | None = None, auto: bool = True,
                 start: float = 0.0) -> None:
        self.timing = timing or default_timing()
        self.rng = np.random.default_rng(seed)
        self.auto = bool(auto)
        self.now = float(start)
        self.current: Blink | None = None
        self.count = 0                       # blinks started so far
        self._next = self._draw_interval(self.now) if self.auto else math.inf

    # -- draws ----------------------------------------------------------------------------------
    def _draw_interval(self, after: float) -> float:
        t = self.timing
        scale = (t.mean_interval - t.min_interval) / t.interval_shape
        return after + t.min_interval + float(self.rng.gamma(t.interval_shape, scale))

    def _draw_blink(self, start: float, origin: float = 0.0) -> Blink:
        t = self.timing
        close, hold, opening = (float(self.rng.uniform(*r)) for r in (t.close, t.hold, t.open))
        return Blink(start, close * (1.0 - origin), hold, opening, origin)

    # -- the clock ------------------------------------------------------------------------------
    def _advance(self, now: float) -> None:
        """Start every automatic blink due by ``now``, in order (several after a long gap)."""
        self.now = max(self.now, float(now))
        while self.auto and self._next <= self.now:
            start = self._next
            busy = self.current is not None and self.current.end > start
            if not busy:
                self.current = self._draw_blink(start)
                self.count += 1
            self._next = self._draw_interval(start)

    def level(self, now: float) -> float:
        """The blink level in [0, 1] at time ``now`` (seconds on the caller's clock)."""
        self._advance(now)
        return 0.0 if self.current is None else self.current.level(self.now)

    def trigger(self, now: float) -> bool:
        """Blink now (a performer's button); False if the lid is already closing or shut."""
        self._advance(now)
        b = self.current
        if b is not None and b.start <= self.now < b.shut:
            return False
        origin = 0.0 if b is None else b.level(self.now)
        self.current = self._draw_blink(self.now, origin)
        self.count += 1
        if self.auto:
            self._next = self._draw_interval(self.now)
        return True

    def set_auto(self, on: bool, now: float) -> None:
        """Switch automatic blinking on or off at ``now``; a blink under way finishes."""
        self._advance(now)
        on = bool(on)
        if on and not self.auto:
            self._next = self._draw_interval(self.now)
        elif not on:
            self._next = math.inf
        self.auto = on

    def action(self, arg: str | None, event) -> None:
        """The app action ``blink[:arg]`` fired by a control event (its timestamp is the time)."""
        arg = arg or "trigger"
        if arg not in ACTIONS:
            raise unknown_name("blink action", arg, ACTIONS)
        now = float(event.timestamp)
        if arg == "trigger":
            self.trigger(now)
        else:
            self.set_auto(not self.auto if arg == "toggle" else arg == "on", now)

    def drive(self, state: FaceState, now: float) -> FaceState:
        """A copy of ``state`` whose ``blink`` is max(the performer's blink, this blinker's level)."""
        out = state.copy()
        out.set("blink", max(state.get("blink"), self.level(now)))
        return out
