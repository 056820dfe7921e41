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
from urllib.parse import parse_qs

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.serial import profile as profiles
from puppeteer.inputs.serial.adapter import SerialSource
from puppeteer.inputs.serial.profile import SerialProfile
from puppeteer.inputs.serial.simulator import SliderBoxSimulator


def _split(spec: str) -> tuple[str, dict[str, str]]:
    # pyserial URLs carry their own "://" and queries; only ours follow the last "?"
    base, _, query = spec.rpartition("?") if "?" in spec else (spec, "", "")
    return base, {k: v[-1] for k, v in parse_qs(query).items()}


def _profile(base: SerialProfile, query: dict[str, str]) -> SerialProfile:
    changes: dict[str, Any] = {}
    try:
        if "baud" in query:
            changes["baud"] = int(query["baud"])
        if "channels" in query:
            changes["channels"] = int(query["channels"])
        if "range" in query:
            changes["low"], changes["high"] = (float(v) for v in query["range"].split(","))
    except ValueError:
        raise UserError("bad serial option: baud and channels are integers, range is low,high") from None
    if "protocol" in query:
        if query["protocol"] not in profiles.PROTOCOLS:
            raise UserError(f"unknown serial protocol {query['protocol']!r}; valid: {', '.join(profiles.PROTOCOLS)}")
        changes["protocol"] = query["protocol"]
    return dataclasses.replace(base, **changes)


def open_serial(spec: str, queue: EventQueue) -> SerialSource:
    base, query = _split(spec)
    if not base:
        raise UserError("serial: needs a port or a profile, e.g. serial:/dev/ttyACM0 or serial:sliderbox8")
    known = {p.name.lower(): p for p in profiles.load_profiles()}
    if base.lower() in known:
        return SerialSource(queue, None, _profile(known[base.lower()], query), query.get("serial"))
    if "profile" in query:
        start = profiles.get(query["profile"])   # UserError naming the known ones
        name = start.name
    else:
        start, name = SerialProfile("serial", baud=9600), base
    return SerialSource(queue, base, _profile(start, query), name=name)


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


def open_sim_sliders(spec: str, queue: EventQueue) -> SimulatedSliderSource:
    _, query = _split(spec)
    box = profiles.get("sliderbox8")
    profile = _profile(dataclasses.replace(box, protocol=query.get("protocol", "framed")), query)
    try:
        rate = float(query.get("rate", 100))
    except ValueError:
        raise UserError(f"bad rate={query['rate']!r}; expected frames per second") from None
    try:
        tick = float(query.get("tick", 0))
    except ValueError:
        raise UserError(f"bad tick={query['tick']!r}; expected seconds") from None
    sim = SliderBoxSimulator(profile.protocol, profile.channels or 8, query.get("pattern", "sweep"),
                             rate, query.get("script"), tick=tick)
    return SimulatedSliderSource(queue, sim, profile)


SCHEMES = {"serial": (open_serial, "serial:PORT|PROFILE[?profile=P&baud=N&protocol=deej|numbers|framed|firmata"
                                   "&channels=N&range=LOW,HIGH&serial=USB_SERIAL]")}
SIMULATORS = {"sliders": (open_sim_sliders, "sim:sliders[?protocol=framed|deej|numbers&pattern=sweep|random|hands|script"
                                            "&script=FILE&rate=100&channels=8&tick=0]")}
