"""``puppeteer record --out TAKE [--config SHOW.toml] [--input URL] [--mapping FILE] [--duration S] [--face RIGDIR]``.

Headless capture from devices: the inputs of the show (or ``--input`` URLs, e.g.
``sim:nanokontrol2?pattern=sweep``) are opened, mapped and recorded into a take file (raw events
and the face state of every frame, docs/takes.md) until ``--duration`` is over or Ctrl-C. A line
a second tells how much is on disk; a disk that fills up or a file that stops being writable is
reported in one line and recording carries on in memory until it can write again.
"""

from __future__ import annotations

import argparse
import math
import signal
import sys
from pathlib import Path

from puppeteer.cli.options import add_face_argument, face_rig_from_args
from puppeteer.errors import UserError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, required=True, metavar="TAKE",
                        help="take file to write (or a folder: a time-stamped name is made in it)")
    parser.add_argument("--config", type=Path, metavar="SHOW.toml", help="show config: inputs and mappings")
    parser.add_argument("--input", dest="inputs", action="append", default=[], metavar="URL",
                        help="an input source, e.g. midi:nanoKONTROL2 or sim:nanokontrol2?pattern=sweep (repeatable)")
    parser.add_argument("--mapping", dest="mappings", action="append", default=[], type=Path, metavar="FILE",
                        help="mapping file (repeatable; default: the mapping of each input's profile)")
    parser.add_argument("--duration", type=float, default=None, metavar="S", help="seconds to record (default: until Ctrl-C)")
    parser.add_argument("--fps", type=float, default=None, help="frames per second (default: the show's, or 60)")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing take file")
    parser.add_argument("--quiet", action="store_true", help="no progress line every second")
    parser.add_argument("--chase-mtc", metavar="PORT", default=None,
                        help="stamp the take with the MIDI Time Code a DAW sends to this MIDI input port")
    parser.add_argument("--timecode-rate", default=None, metavar="24|25|29.97df|30",
                        help="rate of the take's start timecode from the wall clock (default: the take's fps "
                             "when it is one of them, else 30)")
    add_face_argument(parser)


def input_mappings(urls: list[str]) -> tuple[list[Path], list[str]]:
    """Each ``--input``'s default mapping (its resolved profile's, ``puppeteer.inputs.resolve``)
    and the one line for each input that nothing maps."""
    from puppeteer.inputs.resolve import no_mapping_line, resolve
    found, unmapped = [], []
    for url in urls:
        device = resolve(url)
        if device.mapping is not None:
            found.append(device.mapping)
        else:
            unmapped.append(no_mapping_line(device, "run with --mapping FILE"))
    return found, unmapped


def run(args: argparse.Namespace) -> int:
    from puppeteer.takes.show import find_mapping, load_show

    show = load_show(args.config) if args.config else None
    urls = list(show.inputs if show else ()) + args.inputs
    if not urls:
        raise UserError("nothing to record from; give --config SHOW.toml or --input URL")
    mappings = [find_mapping(m) for m in args.mappings]
    unmapped: list[str] = []
    if not mappings:                 # the show's (its devices' and extras), then each --input's default
        defaults, unmapped = input_mappings(args.inputs)
        mappings = list(dict.fromkeys(list(show.mappings if show else ()) + defaults))
        unmapped = list(show.unmapped if show else ()) + unmapped
    fps = args.fps or (show.fps if show else 60.0)
    if not 1 <= fps <= 1000 or (args.duration is not None and args.duration <= 0):
        raise UserError("--fps must be 1..1000 and --duration positive")
    if args.out.exists() and not args.out.is_dir() and not args.overwrite:
        raise UserError(f"take {args.out} exists; choose another name or add --overwrite")

    # the arguments and the show are checked: now the face, the engine and the frame loop
    from puppeteer.face.controls import FaceState
    from puppeteer.inputs.events import EventQueue
    from puppeteer.inputs.open import open_source
    from puppeteer.mapping.engine import MappingEngine
    from puppeteer.mapping.space import mapping_space
    from puppeteer.takes import format as fmt
    from puppeteer.takes.capture import Capture
    from puppeteer.takes.recorder import TakeRecorder
    rig = face_rig_from_args(args, lod=0)  # the take's header names the face it was made for
    state = FaceState(mapping_space())
    engine = MappingEngine(state)
    mapping = engine.load(*mappings) if mappings else None   # raw events are recorded all the same
    queue = EventQueue()
    sources = [open_source(url, queue) for url in urls]
    timecode = record_timecode(args, fps)
    recorder = TakeRecorder(state.space, args.out, fps, fmt.rig_identity(rig), mapping,
                            {"kind": "record", "inputs": urls}, overwrite=args.overwrite, timecode=timecode)
    started = recorder.start()
    timecode.close()
    if timecode.note:
        print(f"note: {timecode.note}", file=sys.stderr, flush=True)
    if not started:
        raise UserError(recorder.message)
    print(recorder.message, file=sys.stderr, flush=True)
    for line in unmapped:            # raw events are still recorded: a mapping can be applied later
        print(f"puppeteer record: {line}", file=sys.stderr, flush=True)
    recorder.on_message = lambda line: print(line, file=sys.stderr, flush=True)

    def progress(frames: int, t: float) -> None:
        if not args.quiet:
            w = recorder.writer
            # rounded down: the line never claims a frame that is not yet durable
            disk = f"{math.floor(w.durable_time * 100) / 100:.2f}" if w and w.durable_time is not None else "0.00"
            print(f"{t:7.2f} s  {frames} frames  {w.events if w else 0} events  on disk up to {disk} s",
                  flush=True)

    capture = Capture(engine, queue, [recorder], fps, args.duration, progress)
    previous = {sig: signal.signal(sig, lambda *_: capture.stop()) for sig in (signal.SIGINT, signal.SIGTERM)}
    for source in sources:
        engine.attach(source)
        source.start()
    try:
        capture.run()
    finally:
        for source in sources:
            source.stop()
        path = recorder.stop()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    complete = recorder.message.startswith("take saved")
    print(f"wrote {path}: {capture.frames} frames" + ("" if complete else " (incomplete, see above)"))
    return 0 if complete else 1


def record_timecode(args: argparse.Namespace, fps: float):
    """The take's start timecode source (``--chase-mtc PORT``, ``--timecode-rate``)."""
    from puppeteer.inputs.midi import backend
    from puppeteer.takes.format import default_timecode_rate
    from puppeteer.takes.mtcsync import RecordTimecode
    from puppeteer.timecode.smpte import parse_rate
    rate = parse_rate(args.timecode_rate or default_timecode_rate(fps))
    try:
        return RecordTimecode(rate, args.chase_mtc, open_input=backend.open_input)
    except backend.MidiUnavailable as exc:
        raise UserError(f"{exc}; {backend.port_list()}") from None
