"""SMPTE timecode (HH:MM:SS:FF) at the four rates MIDI Time Code can carry.

A timecode names a frame, not an instant: at 25 fps ``01:00:00:10`` is frame 90,010 of the day.
29.97 fps video counts 30 frame numbers a second but runs 0.1 % slow; drop-frame timecode keeps
its clock in step with the wall clock by skipping the frame *numbers* 00 and 01 at the start of
every minute except each tenth (SMPTE ST 12-1), written with ``;`` before the frames. Seconds
here are real seconds from midnight: frame ``n`` starts at ``n / fps``.
"""

from __future__ import annotations

import math
import re
import time as _time
from dataclasses import dataclass

from puppeteer.errors import UserError


@dataclass(frozen=True)
class Rate:
    """A timecode rate: ``nominal`` frame numbers per second, ``fps`` real frames per second."""

    name: str
    nominal: int
    fps: float
    drop: bool
    mtc_type: int       # MIDI Time Code's rate code (0: 24, 1: 25, 2: 29.97 drop-frame, 3: 30)

    @property
    def frames_per_day(self) -> int:
        return frame_number(24, 0, 0, 0, self) if not self.drop else 24 * 6 * (self.nominal * 600 - 18)


RATES = {rate.name: rate for rate in (
    Rate("24", 24, 24.0, False, 0),
    Rate("25", 25, 25.0, False, 1),
    Rate("29.97df", 30, 30000 / 1001, True, 2),
    Rate("30", 30, 30.0, False, 3),
)}
BY_MTC_TYPE = {rate.mtc_type: rate for rate in RATES.values()}
DEFAULT_RATE = "30"


def parse_rate(text: str | float) -> Rate:
    """``--timecode-rate`` text -> Rate (``29.97`` means drop-frame, as MTC carries it)."""
    key = str(text).strip().lower().replace(" ", "")
    key = {"29.97": "29.97df", "29.97drop": "29.97df", "24.0": "24", "25.0": "25", "30.0": "30"}.get(key, key)
    rate = RATES.get(key)
    if rate is None:
        raise UserError(f"unknown timecode rate {text!r}; valid: {', '.join(RATES)}")
    return rate


def frame_number(hours: int, minutes: int, seconds: int, frames: int, rate: Rate) -> int:
    """Frames since 00:00:00:00 of the frame that timecode names."""
    n = ((hours * 60 + minutes) * 60 + seconds) * rate.nominal + frames
    if rate.drop:
        total_minutes = hours * 60 + minutes
        n -= 2 * (total_minutes - total_minutes // 10)
    return n


@dataclass(frozen=True, order=True)
class Timecode:
    """One frame's timecode at ``rate``."""

    hours: int
    minutes: int
    seconds: int
    frames: int
    rate: Rate

    @property
    def number(self) -> int:
        """Frames since midnight."""
        return frame_number(self.hours, self.minutes, self.seconds, self.frames, self.rate)

    @property
    def time(self) -> float:
        """Real seconds since midnight at which this frame starts."""
        return self.number / self.rate.fps

    def __str__(self) -> str:
        sep = ";" if self.rate.drop else ":"
        return f"{self.hours:02d}:{self.minutes:02d}:{self.seconds:02d}{sep}{self.frames:02d}"

    def plus(self, frames: int) -> "Timecode":
        return from_number(self.number + frames, self.rate)


def from_number(n: int, rate: Rate) -> Timecode:
    """The timecode of frame ``n`` since midnight (wrapping at 24 hours)."""
    n %= rate.frames_per_day
    if rate.drop:
        per_ten, per_minute = rate.nominal * 600 - 18, rate.nominal * 60 - 2
        tens, rest = divmod(n, per_ten)
        n += 18 * tens + (2 * ((rest - 2) // per_minute) if rest >= 2 else 0)
    frames = n % rate.nominal
    seconds = n // rate.nominal % 60
    minutes = n // (rate.nominal * 60) % 60
    hours = n // (rate.nominal * 3600)
    return Timecode(hours, minutes, seconds, frames, rate)


def from_seconds(seconds: float, rate: Rate) -> Timecode:
    """The timecode of the frame showing at ``seconds`` since midnight."""
    return from_number(int(math.floor(seconds * rate.fps + 1e-6)), rate)


PATTERN = re.compile(r"(\d{1,2}):(\d{2}):(\d{2})([:;.])(\d{2})")


def parse_timecode(text: str, rate: Rate) -> Timecode:
    """``HH:MM:SS:FF`` (``;`` before the frames for drop-frame) at ``rate``; UserError for a
    timecode that does not exist at that rate (frame 30 at 25 fps, 00;01:00;00 drop-frame)."""
    m = PATTERN.fullmatch(str(text).strip())
    if m is None:
        raise UserError(f"bad timecode {text!r}; expected HH:MM:SS:FF (e.g. 01:00:00:00)")
    h, mi, s, f = (int(m.group(i)) for i in (1, 2, 3, 5))
    if h > 23 or mi > 59 or s > 59 or f >= rate.nominal:
        raise UserError(f"bad timecode {text!r} at {rate.name} fps: hours 0-23, minutes and seconds 0-59, "
                        f"frames 0-{rate.nominal - 1}")
    if rate.drop and s == 0 and f < 2 and mi % 10:
        raise UserError(f"timecode {text!r} does not exist in 29.97 drop-frame (frames 00 and 01 are skipped "
                        "at each minute but every tenth)")
    return Timecode(h, mi, s, f, rate)


def time_of_day(unix: float) -> float:
    """Seconds since local midnight of a wall-clock time (a take's timecode from the clock)."""
    t = _time.localtime(unix)
    return t.tm_hour * 3600 + t.tm_min * 60 + t.tm_sec + (unix - math.floor(unix))
