"""Transport for playing a take in the window: play, pause, seek, loop, speed.

``puppeteer play`` (issue 8) reuses the live loop with a take as a state source; the take asks
its ``Transport`` where it is (``position`` in seconds) each frame, and the live app drives it
from the keys (space: play/pause, left/right: seek) and from the panel, which shows a
transport bar whenever ``LiveApp.transport`` is set. ``advance(dt)`` is called once per frame
with the frame's clock step, so a fixed clock gives an exact, repeatable playback.
"""

from __future__ import annotations


class Transport:
    """Play position of something ``length`` seconds long."""

    speeds = (0.25, 0.5, 1.0, 1.5, 2.0)

    def __init__(self, length: float, loop: bool = False, playing: bool = True, speed: float = 1.0) -> None:
        if not length >= 0:
            raise ValueError(f"length must be 0 or more, got {length!r}")
        self.length = float(length)
        self.loop = loop
        self.playing = playing
        self.speed = float(speed)
        self.position = 0.0

    def play(self) -> None:
        if self.position >= self.length and not self.loop:
            self.position = 0.0
        self.playing = True

    def pause(self) -> None:
        self.playing = False

    def toggle(self) -> None:
        self.pause() if self.playing else self.play()

    def seek(self, seconds: float, relative: bool = False) -> None:
        target = self.position + seconds if relative else seconds
        self.position = min(self.length, max(0.0, float(target)))

    def set_speed(self, speed: float) -> None:
        if not speed > 0:
            raise ValueError(f"speed must be positive, got {speed!r}")
        self.speed = float(speed)

    def advance(self, dt: float) -> float:
        """Move on by ``dt`` seconds of clock time (times speed) if playing; the new position."""
        if self.playing and dt > 0:
            self.position += dt * self.speed
            if self.position >= self.length:
                if self.loop and self.length > 0:
                    self.position %= self.length
                else:
                    self.position = self.length
                    self.playing = False
        return self.position

    @property
    def finished(self) -> bool:
        return not self.loop and self.position >= self.length
