"""The transport of a player: play, pause, seek, loop and speed as a clock over the take.

The one transport of the project: ``puppeteer play``, a take under live input (the show's
``[take]``), the panel, the keys and a controller's buttons all drive this class through
``command`` (the app's transport actions), on the frame loop's clock.

The position is a pure function of the loop's clock and the transport calls made so far: each
call re-anchors ``(clock, position)`` and the position runs on from there at ``speed`` while
playing. Given the same clock values and calls, playback visits the same take times, which is
what makes an export or a replay of a session deterministic.
"""

from __future__ import annotations

import math

from puppeteer.errors import UserError, unknown_name


class Transport:
    """Take time for loop-clock time ``now``; ``duration`` is the take's length in seconds."""

    MIN_SPEED, MAX_SPEED = -8.0, 8.0

    def __init__(self, duration: float, speed: float = 1.0, loop: bool = False, playing: bool = True,
                 start: float = 0.0) -> None:
        self.duration = max(0.0, float(duration))
        self.speed = self._check_speed(speed)
        self.loop = loop
        self.playing = playing
        self._anchor_clock: float | None = None
        self._anchor_pos = float(start)

    @classmethod
    def _check_speed(cls, speed: float) -> float:
        if not math.isfinite(speed) or not cls.MIN_SPEED <= speed <= cls.MAX_SPEED:
            raise UserError(f"bad speed {speed!r}; valid: {cls.MIN_SPEED:g} to {cls.MAX_SPEED:g} (1 is real time)")
        return float(speed)

    def position(self, now: float) -> float:
        """The take time shown at loop time ``now`` (the first call anchors the clock)."""
        if self._anchor_clock is None:
            self._anchor_clock = now
        pos = self._anchor_pos
        if self.playing:
            pos += (now - self._anchor_clock) * self.speed
        return self._fold(pos)

    def _fold(self, pos: float) -> float:
        if self.duration <= 0.0:
            return 0.0
        if self.loop:
            return pos % self.duration if pos != self.duration else pos
        return min(self.duration, max(0.0, pos))

    def finished(self, now: float) -> bool:
        """True when playing forwards without looping and the end has been reached."""
        if self.loop or not self.playing:
            return False
        pos = self.position(now)
        return pos >= self.duration if self.speed > 0 else pos <= 0.0 and self.speed < 0

    def _anchor(self, now: float) -> None:
        self._anchor_pos = self.position(now)
        self._anchor_clock = now

    def play(self, now: float) -> None:
        self._anchor(now)
        if not self.loop and self.speed > 0 and self._anchor_pos >= self.duration:
            self._anchor_pos = 0.0  # play at the end starts over
        self.playing = True

    def pause(self, now: float) -> None:
        self._anchor(now)
        self.playing = False

    def toggle(self, now: float) -> None:
        (self.pause if self.playing else self.play)(now)

    def seek(self, pos: float, now: float) -> None:
        self._anchor(now)
        self._anchor_pos = self._fold(float(pos))

    def nudge(self, delta: float, now: float) -> None:
        """Seek relative to the current position (arrow keys)."""
        self.seek(self.position(now) + delta, now)

    def set_speed(self, speed: float, now: float) -> None:
        speed = self._check_speed(speed)
        self._anchor(now)
        self.speed = speed

    def set_loop(self, loop: bool, now: float) -> None:
        self._anchor(now)
        self.loop = loop


#: the speeds the faster/slower commands step through (either direction)
SPEEDS = (0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
#: the transport commands of the app's actions (``play``, ``seek:S``, ``goto:S|start|end``,
#: ``loop[:on|off]``, ``speed:X|faster|slower|reverse``), whoever fires them: a key, a
#: controller button, the panel
COMMANDS = ("play", "pause", "seek", "goto", "loop", "speed")


def stepped(speed: float, faster: bool) -> float:
    """The next speed of SPEEDS above (``faster``) or below the magnitude of ``speed``, same sign."""
    magnitude = abs(speed)
    i = min(range(len(SPEEDS)), key=lambda k: abs(SPEEDS[k] - magnitude))
    i = min(len(SPEEDS) - 1, i + 1) if faster else max(0, i - 1)
    return SPEEDS[i] * (1.0 if speed >= 0 else -1.0)


def _seconds(text: str, command: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise UserError(f"{command} needs seconds, e.g. {command}:5, got {text!r}")
    return value


def command(transport: Transport, name: str, arg: str, now: float) -> str:
    """Apply one transport command at loop time ``now``; returns a short line saying what it did.

    UserError (one line, the valid choices) for an unknown command or argument.
    """
    if name == "play":
        if arg in ("", "toggle"):
            transport.toggle(now)
        elif arg in ("on", "off"):
            (transport.play if arg == "on" else transport.pause)(now)
        else:
            raise UserError(f"unknown play argument {arg!r}; valid: on, off, toggle")
        return "playing" if transport.playing else "paused"
    if name == "pause":
        transport.pause(now)
        return "paused"
    if name == "seek":
        transport.nudge(_seconds(arg or "0", "seek"), now)
    elif name == "goto":
        ends = {"start": 0.0, "end": transport.duration}
        transport.seek(ends[arg] if arg in ends else _seconds(arg or "0", "goto"), now)
    elif name == "loop":
        if arg not in ("", "toggle", "on", "off"):
            raise UserError(f"unknown loop argument {arg!r}; valid: on, off, toggle")
        transport.set_loop(not transport.loop if arg in ("", "toggle") else arg == "on", now)
        return f"loop {'on' if transport.loop else 'off'}"
    elif name == "speed":
        if arg in ("faster", "slower"):
            transport.set_speed(stepped(transport.speed, arg == "faster"), now)
        elif arg == "reverse":
            transport.set_speed(-transport.speed, now)
        else:
            try:
                speed = float(arg)
            except ValueError:
                raise UserError(f"unknown speed {arg!r}; valid: a number from {Transport.MIN_SPEED:g} to "
                                f"{Transport.MAX_SPEED:g}, faster, slower, reverse") from None
            transport.set_speed(speed, now)
        return f"speed {transport.speed:g}x"
    else:
        raise unknown_name("transport command", name, COMMANDS)
    return f"at {transport.position(now):.1f} s"


def status(transport: Transport, now: float) -> str:
    """'12.3 / 30.0 s  playing  1x  loop': what the overlay shows of a playing take."""
    state = "playing" if transport.playing else "paused"
    return (f"{transport.position(now):.1f} / {transport.duration:.1f} s  {state}  {transport.speed:g}x"
            + ("  loop" if transport.loop else ""))
