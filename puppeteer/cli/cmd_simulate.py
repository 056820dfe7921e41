"""``puppeteer simulate PROFILE [--pattern sweep|random|script FILE]``: a controller without hardware.

Plugs a simulated device for the profile into the simulated MIDI backend, reads it with the
real MIDI adapter, maps it with the profile's default mapping (or ``--mapping``) and prints the
face-state changes as they happen, plus app actions and a summary of counters at the end. The
same path as a real controller from the first byte, so it doubles as a check of a mapping file.
"""

from __future__ import annotations

import argparse
import time

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.inputs import profiles
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.source import InputSource
from puppeteer.inputs.midi.simsource import SimulatedMidiSource
from puppeteer.inputs.midi.simulate import PATTERNS, pattern
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.space import mapping_space
from puppeteer.mapping.spec import ACTIONS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("profile", help="device profile, e.g. nanokontrol2, midimix, xtouch_mini; "
                                        "or gamepad, sliders")
    parser.add_argument("--pattern", nargs="+", default=["sweep"], metavar="NAME",
                        help="sweep, random, or script FILE (default sweep)")
    parser.add_argument("--seconds", type=float, default=None,
                        help="how long to run (default 5 for sweep/random, the script's length)")
    parser.add_argument("--mapping", help="mapping file (default: the profile's default mapping)")
    parser.add_argument("--rate", type=float, default=50.0, help="updates per second per control")
    parser.add_argument("--seed", type=int, default=None, help="seed of the random pattern")
    parser.add_argument("--fps", type=float, default=20.0, help="face-state samples per second")


def _pattern_args(words: list[str]) -> tuple[str, str | None]:
    name, rest = words[0], words[1:]
    if name not in PATTERNS:
        raise UserError(f"unknown pattern {name!r}; valid: {', '.join(PATTERNS)}")
    if name == "script" and len(rest) != 1:
        raise UserError("pattern script takes exactly one FILE: --pattern script FILE")
    if name != "script" and rest:
        raise UserError(f"pattern {name} takes no file (got {' '.join(rest)!r})")
    return name, rest[0] if rest else None


def _mapping(args: argparse.Namespace, url: str):
    """The device ``url`` simulates (``puppeteer.inputs.resolve``) and the mapping to play it
    with: ``--mapping``, else its profile's default; UserError with the one line if neither."""
    from puppeteer.inputs.resolve import no_mapping_line, resolve
    device = resolve(url)
    mapping = args.mapping or device.mapping
    if mapping is None:
        raise UserError(no_mapping_line(device, "give one with --mapping FILE"))
    return device, mapping


def _run_other(args: argparse.Namespace) -> int:
    """``simulate gamepad`` (the demo DualShock 4 take, or ``--pattern script TAKE.txt``, a
    hid-recorder file) and ``simulate sliders`` (a slider box on a pseudo-terminal): the real HID
    and serial adapters read them, the profile's default mapping maps them."""
    from urllib.parse import urlencode

    from puppeteer.inputs.open import open_source
    name, script = _pattern_args(args.pattern)
    if args.profile == "gamepad":
        if name == "random":
            raise UserError("simulate gamepad replays a take: --pattern sweep (the demo) or script TAKE.txt")
        options = {"recording": script} if script else {}
    else:
        if args.rate <= 0:
            raise UserError("--rate must be positive")
        options = {"pattern": name, "rate": args.rate, **({"script": script} if script else {})}
    url = f"sim:{args.profile}" + (f"?{urlencode(options)}" if options else "")
    device, mapping = _mapping(args, url)
    title = device.profile.title if device.profile else args.profile
    engine = MappingEngine(FaceState(mapping_space()))
    engine.load(mapping)
    for action in ACTIONS:
        engine.on_action(action, _print_action(action, with_argument=False))
    queue = EventQueue()
    source = open_source(url, queue)
    engine.attach(source)
    seconds = 5.0 if args.seconds is None else args.seconds
    where = f" on {source.simulator.path}" if hasattr(source, "simulator") else ""
    print(f"simulating {title}{where}, mapping {mapping}, {seconds:g} s")
    _loop(engine, source, queue, seconds, 1.0 / args.fps)
    print(f"done: {source.events} events, bad frames: {dict(source.bad) or 'none'}, "
          f"state writes: {engine.stats['writes']}")
    return 0


def run(args: argparse.Namespace) -> int:
    from puppeteer.inputs.open import SIMULATORS
    if args.profile in SIMULATORS:
        return _run_other(args)
    profile = profiles.get(args.profile)
    name, script = _pattern_args(args.pattern)
    if args.rate <= 0 or args.fps <= 0:
        raise UserError("--rate and --fps must be positive")
    _, mapping = _mapping(args, f"sim:{profile.name}")
    state = FaceState(mapping_space())
    engine = MappingEngine(state)
    engine.load(mapping)
    for action in ACTIONS:
        engine.on_action(action, _print_action(action, with_argument=True))
    steps = pattern(name, profile, script, args.rate, args.seed)
    queue = EventQueue()
    source = SimulatedMidiSource(queue, profile, steps)
    engine.attach(source)
    seconds = args.seconds if args.seconds is not None else (
        (max((at for at, _ in steps), default=0.0) + 1.0) if name == "script" else 5.0)
    print(f"simulating {profile.title} on port {source.device.name!r}, pattern {name}, "
          f"mapping {mapping}, {seconds:g} s")
    _loop(engine, source, queue, seconds, 1.0 / args.fps)
    bad = dict(source.bad) or "none"
    print(f"done: {source.events} events, bad bytes/messages: {bad}, ignored: {dict(source.ignored) or 'none'}, "
          f"state writes: {engine.stats['writes']}, feedback sent: {engine.feedback.sent}")
    return 0


def _print_action(action: str, with_argument: bool):
    """The engine's callback for ``action``: one line naming it (and its argument) and the control."""
    def show(arg, event) -> None:
        print(f"  action {action}{':' + arg if with_argument and arg else ''}  (from {event.control})")
    return show


def _loop(engine: MappingEngine, source: InputSource, queue: EventQueue, seconds: float,
          frame: float) -> None:
    shown = engine.state.as_dict()
    start = time.monotonic()
    with source:
        while (now := time.monotonic()) - start < seconds:
            queue.wait(frame)  # wakes early on events; the frame pacing stays at ``frame``
            if time.monotonic() - now < frame:
                time.sleep(max(0.0, frame - (time.monotonic() - now)))
            engine.step(queue.drain())
            current = engine.state.as_dict()
            changed = {k: v for k, v in current.items() if abs(v - shown.get(k, 0.0)) > 5e-4}
            changed.update({k: 0.0 for k in shown if k not in current})
            if changed:
                text = "  ".join(f"{k}={v:.3f}" for k, v in sorted(changed.items()))
                print(f"{now - start:6.2f}s  {text}")
            shown = current
