"""``puppeteer play TAKE``: play a take, an OpenFace CSV or a MIDI file in a window with a transport.

Keys: space play/pause, left/right seek (shift: 5 s), home/end, l loop, -/= speed, 1 normal
speed, r reverse, escape or q quit. ``--offscreen --frames N [--screenshot FILE]`` plays headless
on a fixed clock (tests, servers, bug reports). A ``.mid`` file is played through ``--mapping``
(the mapping engine turns its controller events into the face); ``--mapping`` with a take replays
the take's raw events through another mapping.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from puppeteer.cli import options as options_mod
from puppeteer.errors import UserError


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
    parser.add_argument("--head", default="centre", help="OpenFace head pose: centre or camera")
    parser.add_argument("--offscreen", action="store_true", help="no window: play on a fixed clock into EGL")
    parser.add_argument("--frames", type=int, default=None, help="frames to play (offscreen default: the whole take)")
    parser.add_argument("--fps", type=float, default=60.0, help="offscreen frame rate (default 60)")
    parser.add_argument("--screenshot", type=Path, metavar="FILE.png", help="offscreen: write the last frame")
    options_mod.add_face_argument(parser)
    parser.add_argument("--exit-at-end", action="store_true", help="window: close when the take ends")


def load(args: argparse.Namespace):
    from puppeteer.takes.load import load_any
    from puppeteer.takes.show import find_mapping
    mappings = [find_mapping(m) for m in args.mappings]
    if args.take.suffix.lower() in (".mid", ".midi"):
        from puppeteer.takes.midifile import read_midi
        from puppeteer.takes.remap import take_from_events
        if not mappings:
            raise UserError("a MIDI file plays through a mapping: add --mapping FILE (e.g. nanokontrol2.toml)")
        events = read_midi(args.take, args.port)
        return take_from_events(events, mappings, 60.0, source={"kind": "midi", "file": args.take.name})
    take = load_any(args.take, args.au_scale, args.head)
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
    from puppeteer.render.offscreen import parse_size
    from puppeteer.takes.playback import KEYS, PlayOptions, play_offscreen, play_window
    from puppeteer.takes.transport import Transport

    size = parse_size(args.size)
    Transport._check_speed(args.speed)
    if args.screenshot is not None and not args.offscreen:
        raise UserError("--screenshot needs --offscreen")
    take = load(args)
    print(f"{args.take}: {take.summary()}")
    for problem in take.problems:
        print(f"note: {problem}")
    rig = options_mod.face_rig_from_args(args, lod=0) if args.face else None
    options = PlayOptions(size, args.samples, args.speed, args.loop, args.start, args.view, rig)
    if args.offscreen:
        if not args.fps > 0:
            raise UserError(f"bad --fps {args.fps:g}; expected a positive number")
        frames = args.frames if args.frames is not None else int(take.duration / abs(args.speed) * args.fps) + 1
        if frames < 1:
            raise UserError(f"bad --frames {frames}; expected at least 1")
        hashes = play_offscreen(take, frames, args.fps, options, args.screenshot)
        print(f"played {len(hashes)} frames offscreen" + (f", last frame in {args.screenshot}" if args.screenshot else ""))
        return 0
    import os
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        raise UserError("no display to open a window on; use --offscreen (e.g. --offscreen --screenshot last.png)")
    print("keys: " + "; ".join(f"{k} {v}" for k, v in KEYS.items()))
    drawn = play_window(take, options, exit_at_end=args.exit_at_end, max_frames=args.frames)
    print(f"played {drawn} frames")
    return 0
