"""Source URLs for serial slider boxes, for the ``open_source`` scheme table.

- ``serial:/dev/ttyACM0?baud=115200&protocol=framed&channels=8`` (or any pyserial URL such as
  ``serial:socket://host:7000``): that port; ``profile=sliderbox8`` takes protocol, baud,
  channel count and names from a profile, and the query overrides them;
- ``serial:sliderbox8`` (``?serial=<USB serial number>``): the port found by the profile's USB ids;
- ``sim:sliders?protocol=framed&pattern=sweep&rate=100&channels=8`` (``pattern=script&script=FILE``):
  a simulated box on a pseudo-terminal, read through the same adapter.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.serial import profile as profiles
from puppeteer.inputs.serial.adapter import SerialSource
from puppeteer.inputs.serial.profile import SerialProfile
from puppeteer.inputs.serial.simulator import PATTERNS, SliderBoxSimulator
from puppeteer.inputs.url import Option, Scheme

SERIAL_FORM = ("serial:PORT|PROFILE[?profile=P&baud=N&protocol=deej|numbers|framed|firmata"
               "&channels=N&range=LOW,HIGH&serial=USB_SERIAL]")
SLIDERS_FORM = ("sim:sliders[?protocol=framed|deej|numbers&pattern=sweep|random|hands|script"
                "&script=FILE&rate=100&channels=8&tick=0]")
BOX_OPTIONS = {"baud": Option("integer", None, 1, 10_000_000), "channels": Option("integer", None, 1, 128),
               "range": Option("pair", None), "protocol": Option("choice", None, choices=profiles.PROTOCOLS)}
SERIAL_OPTIONS = {**BOX_OPTIONS, "profile": Option("text", None), "serial": Option("text", None)}
SLIDERS_OPTIONS = {**BOX_OPTIONS, "protocol": Option("choice", "framed", choices=profiles.PROTOCOLS),
                   "pattern": Option("choice", "sweep", choices=PATTERNS), "script": Option("text", None),
                   "rate": Option("number", 100.0, high=10_000.0, above=0.0),
                   "tick": Option("number", 0.0, 0.0, 1.0)}


def _profile(base: SerialProfile, options: dict[str, Any]) -> SerialProfile:
    """``base`` with what the URL's options change (baud, channels, range, protocol)."""
    changes: dict[str, Any] = {key: options[key] for key in ("baud", "channels", "protocol")
                               if options[key] is not None}
    if options["range"] is not None:
        low, high = options["range"]
        if low == high:
            raise UserError(f"serial range {low:g},{high:g} is empty; give two different values low,high")
        changes["low"], changes["high"] = low, high
    return dataclasses.replace(base, **changes)


def _known() -> dict[str, SerialProfile]:
    return {p.name.lower(): p for p in profiles.load_profiles()}


def open_serial(rest: str, options: dict[str, Any], queue: EventQueue) -> SerialSource:
    if not rest:
        raise UserError("serial: needs a port or a profile, e.g. serial:/dev/ttyACM0 or serial:sliderbox8")
    known = _known()
    if rest.lower() in known:
        return SerialSource(queue, None, _profile(known[rest.lower()], options), options["serial"])
    if options["profile"] is not None:
        start = profiles.get(options["profile"])   # UserError naming the known ones
        name = start.name
    else:
        start, name = SerialProfile("serial", baud=9600), rest
    return SerialSource(queue, rest, _profile(start, options), name=name)


def identify_serial(rest: str, options: dict[str, Any]) -> str | None:
    """``serial:sliderbox8`` or ``?profile=sliderbox8`` name the box; a bare port does not."""
    known = _known()
    for name in (rest, options.get("profile")):
        if name and name.lower() in known:
            return known[name.lower()].name
    return None


class SimulatedSliderSource(SerialSource):
    """A SerialSource that owns the simulated box it reads (started and stopped with it)."""

    def __init__(self, queue: EventQueue, simulator: SliderBoxSimulator, profile: SerialProfile) -> None:
        super().__init__(queue, simulator.path, profile)  # events carry the profile name
        self.simulator = simulator

    def start(self):
        if not self.simulator.plugged:
            self.simulator.start()
        return super().start()

    def stop(self, timeout: float = 1.0) -> None:
        super().stop(timeout)
        self.simulator.stop()


SIMULATED_BOX = "sliderbox8"      # the box sim:sliders plays (devices/sliderbox8.toml)


def open_sim_sliders(rest: str, options: dict[str, Any], queue: EventQueue) -> SimulatedSliderSource:
    profile = _profile(profiles.get(SIMULATED_BOX), options)
    sim = SliderBoxSimulator(profile.protocol, profile.channels or 8, options["pattern"],
                             options["rate"], options["script"], tick=options["tick"])
    return SimulatedSliderSource(queue, sim, profile)


def identify_sim_sliders(rest: str, options: dict[str, Any]) -> str | None:
    return SIMULATED_BOX


SCHEMES = {"serial": Scheme(open_serial, SERIAL_FORM, SERIAL_OPTIONS, identify_serial)}
SIMULATORS = {"sliders": Scheme(open_sim_sliders, SLIDERS_FORM, SLIDERS_OPTIONS, identify_sim_sliders)}
