"""``puppeteer play TAKE``: play a take, an OpenFace CSV or a MIDI file in the live app's window.

The window, overlay, control panel, keys and offscreen mode are the live app's
(``puppeteer.app.playback``); the take plays as its state source with a transport: space
play/pause, left/right seek 5 s (shift: 1 s), home/end, l loop, -/= slower/faster, backspace
normal speed, comma reverse; the panel has a transport bar, H lists every key. ``--offscreen
--frames N [--screenshot FILE]`` plays headless on a fixed clock (tests, servers, bug reports).
A ``.mid`` file is played through ``--mapping`` (the mapping engine turns its controller events
into the face); ``--mapping`` with a take replays the take's raw events through another mapping.
``--output URL`` sends each played frame to an avatar app as ``live`` does (docs/bridge.md). A
``.csv`` is an OpenFace or a Live Link Face file, told apart by its columns.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING
from pathlib import Path

from puppeteer.cli import options as options_mod
from puppeteer.errors import UserError

if TYPE_CHECKING:
    from puppeteer.pipeline.types import Surface


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("take", type=Path, metavar="TAKE", help="take file, OpenFace .csv, or .mid (with --mapping)")
    parser.add_argument("--mapping", dest="mappings", action="append", default=[], type=Path, metavar="FILE",
                        help="mapping file for a .mid, or to remap a take's events (repeatable)")
    parser.add_argument("--port", default=None, help="device name the .mid's events carry (to match a mapping)")
    parser.add_argument("--size", default="1280x720", metavar="WxH", help="window or frame size (default 1280x720)")
    parser.add_argument("--samples", type=int, default=4, help="MSAA samples (default 4)")
    parser.add_argument("--speed", type=float, default=1.0, help="playback speed (default 1; negative plays backwards)")
    parser.add_argument("--loop", action="store_true", help="start over at the end")
    parser.add_argument("--start", type=float, default=0.0, metavar="S", help="start at S seconds")
    parser.add_argument("--view", default="front", help="camera preset (default front)")
    parser.add_argument("--au-scale", default="auto", help="OpenFace AU scale: auto, 5 or 1")
    parser.add_argument("--min-confidence", type=float, default=0.5, metavar="C",
                        help="OpenFace rows tracked with confidence below C hold the last good row (default 0.5)")
    parser.add_argument("--head", default="centre", help="OpenFace head pose: centre or camera")
    parser.add_argument("--offscreen", action="store_true", help="no window: play on a fixed clock into EGL")
    parser.add_argument("--frames", type=int, default=None, help="frames to play (offscreen default: the whole take)")
    parser.add_argument("--fps", type=float, default=60.0, help="offscreen frame rate (default 60)")
    parser.add_argument("--screenshot", type=Path, metavar="FILE.png", help="offscreen: write the last frame")
    options_mod.add_face_argument(parser)
    options_mod.add_output_argument(parser)
    parser.add_argument("--mtc-out", metavar="PORT", default=None,
                        help="send MIDI Time Code for the take to this MIDI output port (a DAW follows it)")
    parser.add_argument("--chase-mtc", metavar="PORT", default=None,
                        help="follow the MIDI Time Code a DAW sends to this MIDI input port")
    parser.add_argument("--timecode-rate", default=None, metavar="24|25|29.97df|30",
                        help="MTC rate for a take without a start timecode (default 30)")
    parser.add_argument("--exit-at-end", action="store_true", help="close when the take ends")
    parser.add_argument("--paused", action="store_true", help="start paused (space plays)")
    parser.add_argument("--no-overlay", action="store_true", help="start with the overlay hidden (O shows it)")
    parser.add_argument("--no-panel", action="store_true", help="start with the control panel hidden (P shows it)")


def _midi_file_mapping(path: Path, port: str | None) -> Path:
    """The default mapping of the controller a MIDI file was played on (its ``--port`` or track
    name, resolved as ``midifile:`` URLs are); UserError with the one line when none is known."""
    from urllib.parse import urlencode

    from puppeteer.inputs.resolve import no_mapping_line, resolve
    device = resolve(f"midifile:{path}" + (f"?{urlencode({'port': port})}" if port else ""))
    if device.mapping is None:
        raise UserError(no_mapping_line(device, "a MIDI file plays through a mapping: add --mapping FILE "
                                                "(e.g. nanokontrol2.toml)"))
    return device.mapping


def load(args: argparse.Namespace):
    from puppeteer.takes.load import load_any
    from puppeteer.takes.show import find_mapping
    mappings = [find_mapping(m) for m in args.mappings]
    if args.take.suffix.lower() in (".mid", ".midi"):
        from puppeteer.inputs.midi.file import read_midi
        from puppeteer.takes.remap import take_from_events
        if not mappings:
            mappings = [_midi_file_mapping(args.take, args.port)]
        events = read_midi(args.take, args.port)
        return take_from_events(events, mappings, 60.0, source={"kind": "midi", "file": args.take.name})
    take = load_any(args.take, args.au_scale, args.head, min_confidence=args.min_confidence,
                    rig=options_mod.face_rig_from_args(args, lod=0) if getattr(args, "face", None) else None)
    recorded_on = take.header.get("rig")
    if recorded_on:
        from puppeteer.face.rig import default_rig
        from puppeteer.takes.format import rig_identity
        if recorded_on != rig_identity(options_mod.face_rig_from_args(args, lod=0) if getattr(args, "face", None)
                                       else default_rig(0)):
            take.problems.append(f"recorded on another rig ({recorded_on}); the levels are played by name")
    if take.unplayable:
        take.problems.append(f"not in this face: {', '.join(take.unplayable)} (ignored)")
    if mappings:
        from puppeteer.takes.remap import remap
        if not take.events:
            raise UserError(f"{args.take} has no control events to remap (only face states)")
        take = remap(take, mappings)
    return take


def run(args: argparse.Namespace) -> int:
    from puppeteer.pipeline.clock import FixedClock
    from puppeteer.pipeline.surface import OffscreenSurface, display_available
    from puppeteer.render.size import parse_size
    from puppeteer.takes.transport import Transport

    size = parse_size(args.size)
    options_mod.outputs_from_args(args)         # a bad --output is said before the take is read
    Transport._check_speed(args.speed)
    if args.timecode_rate is not None:
        from puppeteer.timecode.smpte import parse_rate
        parse_rate(args.timecode_rate)
    if args.samples not in (0, 1, 2, 4, 8, 16):
        raise UserError(f"--samples {args.samples} is not a sample count; valid: 0, 2, 4, 8, 16")
    if args.screenshot is not None and not args.offscreen:
        raise UserError("--screenshot needs --offscreen")
    if args.screenshot is not None and not args.screenshot.parent.is_dir():
        raise UserError(f"cannot write screenshot {str(args.screenshot)!r}: no folder {str(args.screenshot.parent)!r}")
    if args.frames is not None and args.frames < 1:
        raise UserError(f"bad --frames {args.frames}; expected at least 1")
    if args.offscreen and not args.fps > 0:
        raise UserError(f"bad --fps {args.fps:g}; expected a positive number")
    if not args.offscreen and not display_available():
        raise UserError("no display to open a window on; use --offscreen (e.g. --offscreen --screenshot last.png)")
    take = load(args)
    print(f"{args.take}: {take.summary()}")
    for problem in take.problems:
        print(f"note: {problem}")
    from puppeteer.app.playback import PlayOptions, key_lines, play   # the app once the take is read
    rig = options_mod.face_rig_from_args(args, lod=0) if args.face else None
    options = PlayOptions(size, args.samples, args.speed, args.loop, args.start, args.view,
                          overlay=not args.no_overlay, panel=not args.no_panel, paused=args.paused, rig=rig,
                          outputs=options_mod.outputs_from_args(args), mtc_out=args.mtc_out,
                          chase_mtc=args.chase_mtc, timecode_rate=args.timecode_rate)
    if args.offscreen:
        frames = args.frames if args.frames is not None else int(take.duration / abs(args.speed) * args.fps) + 1
        surface: Surface = OffscreenSurface(size)
        try:
            drawn = play(take, surface, options, FixedClock(args.fps), frames, args.screenshot, args.exit_at_end)
        finally:
            surface.close()
        print(f"played {drawn} frames offscreen" + (f", last frame in {args.screenshot}" if args.screenshot else ""))
        return 0
    from puppeteer.pipeline.surface import WindowSurface
    from puppeteer.render.context import RenderUnavailable
    try:
        surface = WindowSurface(size, title=f"puppeteer play {args.take.name}")
    except RenderUnavailable as exc:
        raise UserError(f"{exc}; or run with --offscreen") from None
    print("keys: " + "; ".join(key_lines()) + "; h all keys")
    try:
        drawn = play(take, surface, options, frames=args.frames, exit_at_end=args.exit_at_end)
    except KeyboardInterrupt:
        drawn = -1
    finally:
        surface.close()
    print(f"played {drawn} frames" if drawn >= 0 else "stopped")
    return 0
