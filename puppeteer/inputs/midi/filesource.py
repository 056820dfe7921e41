"""``midifile:PATH``: a Standard MIDI File played as if it were a live MIDI controller.

The file's channel messages (all tracks, merged in time) are sent on their schedule down the
wire of a simulated device on the simulated MIDI backend, and an ordinary MidiSource reads that
port: ByteStream, mido's parser, the adapter, the decoder, then whatever mapping the app plays.
The device is named ``port`` (default: the file's first track name, which is the controller's
port name in files that ``puppeteer export --midi`` wrote), so the mapping's device selector
picks it as it would pick the controller.

Form: ``midifile:PATH[?port=NAME&speed=1&loop=0]``.
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.midi import simbackend
from puppeteer.inputs.midi.backend import SIM
from puppeteer.inputs.midi.simsource import PlayedMidiSource
from puppeteer.inputs.midi.file import midi_steps, tracks
from puppeteer.inputs.midi.simulate import Player
from puppeteer.inputs.url import Option, Scheme

FORM = "midifile:PATH[?port=NAME&speed=1&loop=0]"


class MidiFileSource(PlayedMidiSource):
    """Plays ``path`` through a simulated port into the real MIDI adapter."""

    def __init__(self, queue: EventQueue, path: Path | str, port: str | None = None, speed: float = 1.0,
                 loop: bool = False) -> None:
        self.path = Path(path)
        found = tracks(self.path)
        if not found:
            raise UserError(f"{self.path}: no channel messages to play")
        name = port or found[0][0]
        steps = sorted((s for _, msgs, _ in found for s in midi_steps(msgs)), key=lambda s: s[0])
        self.length = steps[-1][0]
        super().__init__(queue, selector=name.replace("[", "[[]"), backend_name=SIM, feedback=False,
                         name=f"midifile:{self.path.name}")
        self.device = simbackend.plug(name, output=False)
        self.player = Player(self.device, self._schedule(steps, loop), ready=lambda: self.status == "connected",
                             speed=speed)

    def _schedule(self, steps, loop: bool):
        if not loop:
            return steps
        period = self.length + 0.5
        return ((t + n * period, data) for n in itertools.count() for t, data in steps)

    @property
    def done(self):
        """An Event set when the whole file has been sent (never, when looping)."""
        return self.player.done



OPTIONS = {"port": Option("text", None), "speed": Option("number", 1.0, high=16.0, above=0.0),
           "loop": Option("flag", False)}


def open_midifile(rest: str, options: dict[str, Any], queue: EventQueue) -> MidiFileSource:
    if not rest or not Path(rest).is_file():
        raise UserError(f"no MIDI file {rest!r}; form: {FORM}")
    return MidiFileSource(queue, rest, options["port"], options["speed"], options["loop"])


def identify_midifile(rest: str, options: dict[str, Any]) -> str | None:
    """The controller the file plays: its ``port=`` or first track name, as a port name."""
    from puppeteer.inputs import profiles  # noqa: PLC0415 - profiles only when a MIDI file's controller is identified
    name = options.get("port")
    if name is None:
        try:
            found = tracks(Path(rest))
        except (UserError, OSError):
            return None              # opening it says what is wrong with the file
        name = found[0][0] if found else None
    profile = profiles.match_port(name, "midi") if name else None
    return profile.name if profile else None


SCHEMES = {"midifile": Scheme(open_midifile, FORM, OPTIONS, identify_midifile)}
