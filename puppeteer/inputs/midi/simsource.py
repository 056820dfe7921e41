"""A simulated controller and the real MIDI adapter reading it, started and stopped together.

``sim:nanokontrol2?pattern=sweep`` gives one of these: a SimDevice plugged on the simulated
backend under a port name the profile recognises, a Player driving it, and an ordinary
MidiSource (on the simulated backend) reading it. The adapter cannot tell it from hardware.
"""

from __future__ import annotations

from typing import Iterable

from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.midi import simbackend
from puppeteer.inputs.midi.backend import SIM
from puppeteer.inputs.midi.simulate import Player, Step
from puppeteer.inputs.midi.source import MidiSource
from puppeteer.inputs.profiles import Profile


def sim_port_name(profile: Profile) -> str:
    """A free port name that the profile's port patterns match, e.g. 'nanoKONTROL2 (simulated)'."""
    stem = profile.ports[0].strip("*") if profile.ports else profile.name
    taken = {d["name"] for d in simbackend.get_devices()}
    n = 1
    while True:
        name = f"{stem} (simulated)" if n == 1 else f"{stem} #{n} (simulated)"
        if name not in taken:
            return name if profile.matches(name) else f"{profile.name} {name}"
        n += 1


class PlayedMidiSource(MidiSource):
    """A MidiSource reading a simulated device that a Player thread drives (``self.device``,
    ``self.player``, set by the subclass): the player starts after the adapter, so nothing is sent
    before a port can be open, and stops before it; the device is unplugged last."""

    device: simbackend.SimDevice
    player: Player

    def start(self) -> "PlayedMidiSource":
        super().start()
        if not self.player._thread.is_alive() and not self.player.done.is_set():
            self.player.start()
        return self

    def stop(self, timeout: float = 1.0) -> None:
        self.player.stop()
        super().stop(timeout)
        self.device.unplug()


class SimulatedMidiSource(PlayedMidiSource):
    def __init__(self, queue: EventQueue, profile: Profile, steps: Iterable[Step],
                 feedback: bool = True, speed: float = 1.0, tick: float = 0.0) -> None:
        port = sim_port_name(profile)
        super().__init__(queue, selector=port.replace("[", "[[]"), backend_name=SIM,
                         feedback=feedback, name=f"sim:{profile.name}")
        self.profile = profile
        self.device = simbackend.plug(port)
        self.player = Player(self.device, steps, ready=lambda: self.status == "connected", speed=speed,
                             tick=tick)

