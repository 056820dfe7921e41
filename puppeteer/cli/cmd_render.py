"""``puppeteer render``: one offscreen frame of the posed face to a PNG.

The frame is the frame composer's (``pipeline/headless.py``), as in the live loop and an export:
the head pose controls turn the head, the gaze controls aim the eyes.

Runs headless (EGL through Mesa's llvmpipe works without a GPU or a display), so it is the
command to check a pose, make documentation images or file a bug report from any machine.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from puppeteer.cli import options
from puppeteer.errors import UserError
from puppeteer.face import controls as face_controls
from puppeteer.render.camera import VIEWS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, required=True, metavar="FILE.png", help="where to write the image")
    parser.add_argument("--size", default="800x800", metavar="WxH", help="image size in pixels (default 800x800)")
    parser.add_argument("--view", default="front", metavar="|".join(VIEWS),
                        help="camera preset (default front)")
    parser.add_argument("--lod", type=int, default=0, choices=options.LODS, help="level of detail (default 0)")
    parser.add_argument("--iris", default=None, metavar="COLOUR", help="iris colour from configs/face/eyes.toml")
    options.add_background_argument(parser)
    options.add_face_argument(parser)
    options.add_pose_arguments(parser)


def run(args: argparse.Namespace) -> int:
    from puppeteer.render.background import parse_backdrop
    from puppeteer.render.size import parse_size

    # every argument is checked before the face and the renderers load (a mistake is told at once)
    size = parse_size(args.size)
    if args.view not in VIEWS:
        raise UserError(f"unknown view {args.view!r}; valid: {', '.join(VIEWS)}")
    if args.out.suffix.lower() != ".png":
        raise UserError(f"--out {str(args.out)!r} must name a .png file")
    if not args.out.parent.is_dir():
        raise UserError(f"cannot write {args.out}: no folder {str(args.out.parent)!r}")
    options.check_combine_argument(args.combine)
    backdrop = parse_backdrop(args.background)
    state = options.state_from_args(args, face_controls.default_space())

    from puppeteer.pipeline.compose import DRAWN_CONTROLS
    from puppeteer.pipeline.headless import HeadlessFace
    rig = options.face_rig_from_args(args)
    with HeadlessFace(rig, size, args.view, iris=args.iris, combine=args.combine, dc=args.dc,
                      wrinkles=args.wrinkles, backdrop=backdrop) as face:
        image = face.image(state)
    options.note_undriven(state, rig.controls + DRAWN_CONTROLS)
    try:
        image.save(args.out)
    except OSError as exc:
        raise UserError(f"cannot write {args.out}: {exc.strerror or exc}") from None
    print(f"wrote {args.out} ({size[0]}x{size[1]}, {args.view}, background {backdrop})")
    return 0
