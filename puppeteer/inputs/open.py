"""One function to open any input source from a URL-like string: ``open_source(url, queue)``.

As pyserial's ``serial_for_url``: the scheme picks a ``Scheme`` from ``SCHEMES``; the rest of the
string goes to its opener and its ``?key=value&...`` options are read by the one option parser
(``puppeteer.inputs.url``) against the scheme's own option table, so a wrong URL gets one line
saying what would have been right. Each scheme also says what device a URL names
(``identify``: a profile name, or None), which ``puppeteer.inputs.resolve`` turns into the
device's profile and default mapping. Other input kinds register their own schemes
(``register_scheme("hid", Scheme(...))``) and simulators (``register_simulator("gamepad", ...)``);
MIDI and simulated MIDI controllers are built in:

- ``midi:`` all inputs; ``midi:<profile | port name | pattern>``; options ``feedback=0`` (no
  feedback output), ``backend=<mido backend module>`` (``sim`` for the simulated one).
- ``sim:<profile>?pattern=sweep|random|script&script=FILE&rate=50&seed=N&period=4&speed=1&tick=0``:
  a simulated controller read by the real MIDI adapter (``tick``: send what is due within that
  many seconds together, as USB packets do).

The source is returned unstarted; call ``start()`` (or use it as a context manager).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from puppeteer.errors import UserError
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.source import InputSource
from puppeteer.inputs.url import Option, Scheme, SplitUrl, read_options, split_url

SCHEMES: dict[str, Scheme] = {}
SIMULATORS: dict[str, Scheme] = {}


def register_scheme(name: str, scheme: Scheme) -> None:
    SCHEMES[name] = scheme


def register_simulator(name: str, scheme: Scheme) -> None:
    SIMULATORS[name] = scheme


def forms() -> str:
    return "; ".join(s.form for s in SCHEMES.values())


@dataclass(frozen=True)
class ParsedUrl:
    """A URL read against its scheme: the scheme, the rest and the typed options."""

    split: SplitUrl
    scheme: Scheme
    rest: str
    options: dict[str, Any]

    @property
    def name(self) -> str:
        return self.split.scheme


def parse(url: str) -> ParsedUrl:
    """Read ``url`` against its scheme (a ``sim:`` simulator's own table for ``sim:gamepad``);
    UserError for an unknown scheme or option, a repeated option or a bad value."""
    split = split_url(url, forms())
    scheme = SCHEMES.get(split.scheme)
    if scheme is None:
        raise UserError(f"unknown input scheme {split.scheme!r} in {url!r}; valid: {forms()}")
    if split.scheme == "sim" and split.rest in SIMULATORS:
        scheme = SIMULATORS[split.rest]
    return ParsedUrl(split, scheme, split.rest, read_options(split.pairs, scheme.options, url, scheme.form))


def open_source(url: str, queue: EventQueue) -> InputSource:
    parsed = parse(url)
    return parsed.scheme.open(parsed.rest, dict(parsed.options), queue)


# -- built-in schemes ----------------------------------------------------------------------
MIDI_FORM = "midi:[profile|port|pattern][?feedback=0&backend=sim|<mido backend>]"
SIM_FORM = "sim:<profile>[?pattern=sweep|random|script&script=FILE&rate=50&seed=N&period=4&speed=1&tick=0]"
MIDI_OPTIONS = {"feedback": Option("flag", True), "backend": Option("text", None)}
SIM_OPTIONS = {"pattern": Option("text", "sweep"), "script": Option("text", None),
               "rate": Option("number", 50.0, above=0.0), "seed": Option("integer", None),
               "period": Option("number", 4.0, above=0.0), "speed": Option("number", 1.0, above=0.0),
               "feedback": Option("flag", True), "tick": Option("number", 0.0, 0.0, 0.1)}


def _midi(rest: str, options: dict[str, Any], queue: EventQueue) -> InputSource:
    from puppeteer.inputs.midi.backend import SIM
    from puppeteer.inputs.midi.source import MidiSource
    backend_name = SIM if options["backend"] == "sim" else options["backend"]
    return MidiSource(queue, rest, backend_name=backend_name, feedback=options["feedback"])


def _midi_profile(rest: str, options: dict[str, Any]) -> str | None:
    """A MIDI URL names a profile (``midi:nanokontrol2``) or a port its patterns match."""
    from puppeteer.inputs import profiles
    if not rest:
        return None                  # every input: which devices is known once they are open
    found = profiles.find(rest) or profiles.match_port(rest, "midi")
    return found.name if found else None


def _sim(rest: str, options: dict[str, Any], queue: EventQueue) -> InputSource:
    from puppeteer.inputs import profiles
    from puppeteer.inputs.midi.simsource import SimulatedMidiSource
    from puppeteer.inputs.midi.simulate import pattern
    try:
        profile = profiles.get(rest)
    except UserError as exc:
        extra = f"; simulators: {', '.join(SIMULATORS)}" if SIMULATORS else ""
        raise UserError(f"{exc}{extra}") from None
    steps = pattern(options["pattern"], profile, options["script"], options["rate"], options["seed"],
                    options["period"])
    return SimulatedMidiSource(queue, profile, steps, feedback=options["feedback"], speed=options["speed"],
                               tick=options["tick"])


def _sim_profile(rest: str, options: dict[str, Any]) -> str | None:
    from puppeteer.inputs import profiles
    found = profiles.find(rest)
    return found.name if found else None


register_scheme("midi", Scheme(_midi, MIDI_FORM, MIDI_OPTIONS, _midi_profile))
register_scheme("sim", Scheme(_sim, SIM_FORM, SIM_OPTIONS, _sim_profile))


# -- HID pads, serial boxes, OSC, MIDI files (their URL modules document the forms) --------
def _register_other_kinds() -> None:
    from puppeteer.inputs.hid import urls as hid_urls
    from puppeteer.inputs.osc import urls as osc_urls
    from puppeteer.inputs.serial import urls as serial_urls
    from puppeteer.inputs.midi import filesource as midisource

    for module in (hid_urls, serial_urls, osc_urls, midisource):
        for name, scheme in module.SCHEMES.items():
            register_scheme(name, scheme)
        for name, scheme in getattr(module, "SIMULATORS", {}).items():
            register_simulator(name, scheme)


_register_other_kinds()
