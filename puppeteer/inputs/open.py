"""One function to open any input source from a URL-like string: ``open_source(url, queue)``.

As pyserial's ``serial_for_url``: the scheme picks a factory from ``SCHEMES``, the rest of the
string and its ``?key=value&...`` options go to it, and each scheme documents the form it
expects, so a wrong URL gets one line saying what would have been right. Other input kinds
register their own schemes (``register_scheme("hid", ...)``) and simulators
(``register_simulator("gamepad", ...)``); MIDI and simulated MIDI controllers are built in:

- ``midi:`` all inputs; ``midi:<profile | port name | pattern>``; options ``feedback=0`` (no
  feedback output), ``backend=<mido backend module>`` (``sim`` for the simulated one).
- ``sim:<profile>?pattern=sweep|random|script&script=FILE&rate=50&seed=N&period=4&speed=1&tick=0``:
  a simulated controller read by the real MIDI adapter (``tick``: send what is due within that
  many seconds together, as USB packets do).

The source is returned unstarted; call ``start()`` (or use it as a context manager).
"""

from __future__ import annotations

from typing import Callable
from urllib.parse import parse_qsl

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.source import InputSource

Factory = Callable[[str, dict[str, str], EventQueue], InputSource]
SCHEMES: dict[str, tuple[Factory, str]] = {}
SIMULATORS: dict[str, tuple[Factory, str]] = {}


def register_scheme(name: str, factory: Factory, form: str) -> None:
    SCHEMES[name] = (factory, form)


def register_simulator(name: str, factory: Factory, form: str) -> None:
    SIMULATORS[name] = (factory, form)


def parse_url(url: str) -> tuple[str, str, dict[str, str]]:
    scheme, sep, rest = url.partition(":")
    if not sep:
        raise UserError(f"not an input URL {url!r}; forms: {forms()}")
    rest, _, query = rest.partition("?")
    try:
        options = dict(parse_qsl(query, keep_blank_values=True, strict_parsing=bool(query)))
    except ValueError:
        raise UserError(f"bad options {query!r} in input URL {url!r}; expected key=value&key=value") from None
    return scheme.lower(), rest, options


def forms() -> str:
    return "; ".join(form for _, form in SCHEMES.values())


def open_source(url: str, queue: EventQueue) -> InputSource:
    scheme, rest, options = parse_url(url)
    if scheme not in SCHEMES:
        raise UserError(f"unknown input scheme {scheme!r} in {url!r}; valid: {forms()}")
    factory, form = SCHEMES[scheme]
    return factory(rest, options, queue)


def option(options: dict[str, str], key: str, kind: type, default, form: str):
    """Read and convert one URL option; UserError naming the key, the value and the form."""
    if key not in options:
        return default
    text = options.pop(key)
    try:
        if kind is bool:
            if text.lower() not in ("1", "0", "true", "false", "yes", "no", "on", "off"):
                raise ValueError
            return text.lower() in ("1", "true", "yes", "on")
        return kind(text)
    except ValueError:
        raise UserError(f"bad value {text!r} for option {key!r}; expected {kind.__name__} ({form})") from None


def no_more(options: dict[str, str], form: str) -> None:
    if options:
        raise UserError(f"unknown option {sorted(options)[0]!r}; form: {form}")


# -- built-in schemes ----------------------------------------------------------------------
MIDI_FORM = "midi:[profile|port|pattern][?feedback=0&backend=sim|<mido backend>]"
SIM_FORM = "sim:<profile>[?pattern=sweep|random|script&script=FILE&rate=50&seed=N&period=4&speed=1&tick=0]"


def _midi(rest: str, options: dict[str, str], queue: EventQueue) -> InputSource:
    from puppeteer.inputs.midi.backend import SIM
    from puppeteer.inputs.midi.source import MidiSource
    feedback = option(options, "feedback", bool, True, MIDI_FORM)
    backend_name = option(options, "backend", str, None, MIDI_FORM)
    no_more(options, MIDI_FORM)
    if backend_name == "sim":
        backend_name = SIM
    return MidiSource(queue, rest, backend_name=backend_name, feedback=feedback)


def _sim(rest: str, options: dict[str, str], queue: EventQueue) -> InputSource:
    if rest in SIMULATORS:
        return SIMULATORS[rest][0](rest, options, queue)
    from puppeteer.inputs import profiles
    from puppeteer.inputs.midi.simsource import SimulatedMidiSource
    from puppeteer.inputs.midi.simulate import pattern
    try:
        profile = profiles.get(rest)
    except UserError as exc:
        extra = f"; simulators: {', '.join(SIMULATORS)}" if SIMULATORS else ""
        raise UserError(f"{exc}{extra}") from None
    name = option(options, "pattern", str, "sweep", SIM_FORM)
    script = option(options, "script", str, None, SIM_FORM)
    rate = option(options, "rate", float, 50.0, SIM_FORM)
    seed = option(options, "seed", int, None, SIM_FORM)
    period = option(options, "period", float, 4.0, SIM_FORM)
    speed = option(options, "speed", float, 1.0, SIM_FORM)
    feedback = option(options, "feedback", bool, True, SIM_FORM)
    tick = option(options, "tick", float, 0.0, SIM_FORM)
    no_more(options, SIM_FORM)
    if rate <= 0 or period <= 0 or speed <= 0:
        raise UserError(f"rate, period and speed must be positive; form: {SIM_FORM}")
    if not 0 <= tick <= 0.1:
        raise UserError(f"tick {tick:g} is out of range 0..0.1 s; form: {SIM_FORM}")
    steps = pattern(name, profile, script, rate, seed, period)
    return SimulatedMidiSource(queue, profile, steps, feedback=feedback, speed=speed, tick=tick)


register_scheme("midi", _midi, MIDI_FORM)
register_scheme("sim", _sim, SIM_FORM)


# -- HID pads, serial boxes, OSC, MIDI files (their URL modules document the forms) --------
def _register_other_kinds() -> None:
    from urllib.parse import urlencode

    from puppeteer.inputs.hid import urls as hid_urls
    from puppeteer.inputs.osc import urls as osc_urls
    from puppeteer.inputs.serial import urls as serial_urls
    from puppeteer.inputs.midi import filesource as midisource

    def wrap(opener):
        return lambda rest, options, queue: opener(rest + ("?" + urlencode(options) if options else ""), queue)

    for module in (hid_urls, serial_urls, osc_urls, midisource):
        for name, (opener, form) in module.SCHEMES.items():
            register_scheme(name, wrap(opener), form)
        for name, (opener, form) in getattr(module, "SIMULATORS", {}).items():
            register_simulator(name, wrap(opener), form)


_register_other_kinds()
