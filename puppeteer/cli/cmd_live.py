"""``puppeteer live``: perform the face with controllers in a window (or offscreen).

    puppeteer live [--config SHOW.toml] [--size WxH] [--fullscreen] [--monitor N]
                   [--offscreen] [--frames N --screenshot FILE] [--stats [--json]] [--aa MODE | --msaa N]
                   [--scale S|auto] [--no-vsync] [--output vmc:[HOST][:PORT]] [--output osc-out:[HOST][:PORT]]

Without ``--config`` the devices plugged in are found and mapped with their profiles' default
mappings; each input subsystem that cannot work here gets one line. Without a display the
command says so in one line and suggests ``--offscreen``, which runs the same loop into a
headless EGL context (servers, tests, streaming pipelines). ``--frames N --screenshot FILE``
draws N frames and writes the last one, overlay included; ``--stats`` prints frame time and
event-to-swap latency (median and p99) on exit, with ``--json`` as one JSON object (the same
keys on any machine, for comparing a GPU run with a software one). ``--output URL`` (repeatable,
added to the show's ``[[output]]``) sends every frame's face to an avatar app over VMC or as OSC
(docs/bridge.md). The show file format is in docs/live.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import logging
import sys
from typing import Any
from pathlib import Path

from puppeteer.cli import options
from puppeteer.errors import UserError

WAIT_DEVICES = 5.0   # seconds a fixed-length run waits for its devices before the first frame


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", metavar="SHOW.toml", help="show file (devices, mappings, presets, keys)")
    parser.add_argument("--size", metavar="WxH", help="window or frame size (default the show's, 1280x720)")
    parser.add_argument("--fullscreen", action="store_true", help="start fullscreen")
    parser.add_argument("--monitor", type=int, default=None, metavar="N", help="monitor for fullscreen (0 primary)")
    parser.add_argument("--offscreen", action="store_true", help="no window: draw into a headless EGL context")
    parser.add_argument("--frames", type=int, default=None, metavar="N", help="draw N frames, then exit")
    parser.add_argument("--screenshot", metavar="FILE.png", help="with --frames: write the last frame here")
    parser.add_argument("--stats", action="store_true", help="print frame time and input latency on exit")
    parser.add_argument("--json", action="store_true", help="with --stats: print the statistics as one JSON object")
    parser.add_argument("--aa", metavar="MODE", help="antialiasing: fxaa (default), msaa4, msaa2, msaa2-fxaa, msaa8, none")
    parser.add_argument("--msaa", type=int, default=None, metavar="N", help="MSAA samples (0, 2, 4, 8, 16), the same as --aa msaaN")
    parser.add_argument("--scale", metavar="S", help="the face's render scale, 0.25..1, or auto (dynamic resolution); "
                        "the overlay and panel stay sharp")
    parser.add_argument("--no-vsync", action="store_true", help="do not wait for the display (measure raw speed)")
    parser.add_argument("--fps", type=float, default=None, help="pace an --offscreen run to this frame rate")
    parser.add_argument("--no-overlay", action="store_true", help="start with the overlay hidden")
    options.add_background_argument(parser, live=True)
    options.add_face_argument(parser)
    options.add_output_argument(parser)
    parser.add_argument("--panel", action="store_true", help="start with the control panel open")


def _show(args: argparse.Namespace):
    from puppeteer.app.detect import DEMO_HINT, detect, detected_show
    from puppeteer.app.show import load_show
    if args.config:
        show = load_show(args.config)
        notes: list[str] = []
    else:
        found = detect()
        show = detected_show(found)
        notes = list(found.missing) + list(found.ignored)
        if not found.devices:
            notes.append(f"no controllers found: the control panel is open; {DEMO_HINT}")
    changes: dict[str, Any] = {}
    if args.size:
        from puppeteer.render.size import parse_size
        changes["size"] = parse_size(args.size)
    if args.fullscreen:
        changes["fullscreen"] = True
    if args.monitor is not None:
        if args.monitor < 0:
            raise UserError(f"--monitor must be 0 or more, got {args.monitor}")
        changes["monitor"] = args.monitor
    if args.aa is not None and args.msaa is not None:
        raise UserError(f"give --aa {args.aa} or --msaa {args.msaa}, not both (--msaa N is --aa msaaN)")
    if args.msaa is not None:
        if args.msaa not in (0, 1, 2, 4, 8, 16):
            raise UserError(f"--msaa {args.msaa} is not a sample count; valid: 0, 2, 4, 8, 16")
        changes["msaa"] = args.msaa
    if args.aa is not None:
        from puppeteer.render.antialias import antialias
        changes["aa"], changes["msaa"] = antialias(args.aa).name, None
    if args.scale is not None:
        from puppeteer.render.scale import parse_scale
        changes["scale"] = parse_scale(args.scale)
    if args.no_vsync:
        changes["vsync"] = False
    if args.fps is not None:
        if not 1 <= args.fps <= 1000:
            raise UserError(f"--fps {args.fps:g} is out of range 1..1000")
        changes["fps"] = args.fps
    if args.no_overlay:
        changes["overlay"] = False
    if args.panel:
        changes["panel"] = True
    if args.outputs:
        changes["outputs"] = options.outputs_from_args(args, show.outputs)
    if args.offscreen and args.frames is None and changes.get("fps", show.fps) is None:
        changes["fps"] = 60.0          # an endless headless run is paced, never a busy loop
    return dataclasses.replace(show, **changes), notes


def _surface(args: argparse.Namespace, show):
    from puppeteer.pipeline.surface import OffscreenSurface, WindowSurface
    if args.offscreen:
        return OffscreenSurface(show.size)
    from puppeteer.render.context import RenderUnavailable
    try:
        return WindowSurface(show.size, title=show.title, vsync=show.vsync,
                             fullscreen=show.fullscreen, monitor=show.monitor)
    except RenderUnavailable as exc:
        raise UserError(f"{exc}; or run with --offscreen") from None


class _LiveLines(logging.Handler):
    """The overlay's messages, also as lines on stderr (a headless run keeps the story)."""

    def emit(self, record: logging.LogRecord) -> None:
        if record.name == "puppeteer.live":
            print(f"puppeteer live: {record.getMessage()}", file=sys.stderr)


def run(args: argparse.Namespace) -> int:
    if args.frames is not None and args.frames < 1:
        raise UserError(f"--frames must be at least 1, got {args.frames}")
    if args.json and not args.stats:
        raise UserError("--json needs --stats (it is the form the statistics are printed in)")
    if args.screenshot and args.frames is None:
        raise UserError("--screenshot needs --frames N (the last of N frames is written)")
    screenshot = Path(args.screenshot) if args.screenshot else None
    if screenshot is not None and not screenshot.parent.is_dir():
        raise UserError(f"cannot write screenshot {str(screenshot)!r}: no folder {str(screenshot.parent)!r}")
    from puppeteer.pipeline.surface import display_available
    if not args.offscreen and not display_available():
        raise UserError("no display (DISPLAY is not set): cannot open a window; "
                        "run with --offscreen to draw into a headless context")
    logger = logging.getLogger("puppeteer")
    handler = _LiveLines(logging.WARNING)
    logger.addHandler(handler)
    try:
        return _perform(args, screenshot)
    finally:
        logger.removeHandler(handler)


def _perform(args: argparse.Namespace, screenshot: Path | None) -> int:
    from puppeteer.render.background import parse_backdrop
    backdrop = parse_backdrop(args.background)
    if backdrop.alpha:
        raise UserError("--background transparent: a live window has no alpha; use a key colour such as "
                        "--background '#00ff00' and a colour-key filter in OBS")
    show, notes = _show(args)
    surface = _surface(args, show)
    from puppeteer.app.live import LiveApp
    app = None
    try:
        app = LiveApp(show, surface, rig=options.face_rig_from_args(args, lod=0), backdrop=backdrop)
        if args.frames is None or args.frames >= 40:
            app.stats.warmup = 10          # start-up frames (shader compiles, first events) aside
        for line in notes:
            app.messages.say(line, "warning", key=f"note:{line}", ttl=10.0)
        if args.frames is not None and app.devices.devices:
            for label in app.devices.wait_connected(WAIT_DEVICES):
                app.messages.say(f"{label} did not connect within {WAIT_DEVICES:g} s", "warning")
        app.run(args.frames, screenshot)
    except KeyboardInterrupt:
        pass
    finally:
        if app is not None:
            summary = dataclasses.replace(app.stats.summary(), scale=app.loop.frames.scale)
            renderer = str(surface.ctx.info.get("GL_RENDERER", ""))
            app.close()
        surface.close()
    if args.stats and app is not None:
        if args.json:
            import json
            print(json.dumps(dict(summary.as_dict(), aa=app.show.antialias.name, size=list(app.surface.size),
                                  renderer=renderer)))
        else:
            for line in summary.lines():
                print(line)
    return 0
