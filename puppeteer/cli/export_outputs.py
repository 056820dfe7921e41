"""The output checks of ``puppeteer export``, made before anything is read or rendered.

Kept apart from the command so the rules (puppeteer/outputs.py) are applied in one call: no
output may be one of the inputs (the take, a mapping, the ``--face`` rig), an existing file is
replaced only with ``--overwrite``, links are refused, and PNG frames never land on frames of an
earlier export unless ``--overwrite``.
"""

from __future__ import annotations

import argparse

from puppeteer import outputs
from puppeteer.errors import UserError

FILE_OPTIONS = ("video", "csv", "midi", "livelink", "obj", "rig")


def add_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--overwrite", action="store_true",
                        help="replace existing output files (and frames in --frames DIR)")


#: the file name ending each output must have, told before anything is read (an export that
#: failed on its last output after writing the others would leave the user half of what they asked)
SUFFIXES = {"pc2": (".pc2", "a .pc2 file (the rest mesh goes beside it as .obj)"),
            "gltf": (".glb", "a .glb file (binary glTF)")}


def check(args: argparse.Namespace) -> None:
    """UserError naming the first output that may not be written."""
    for name, (suffix, what) in SUFFIXES.items():
        path = getattr(args, name, None)
        if path is not None and path.suffix.lower() != suffix:
            raise UserError(f"--{name} {str(path)!r} must name {what}")
    inputs = [args.take, *args.mappings, getattr(args, "face", None)]
    files = [(f"--{name}", getattr(args, name)) for name in FILE_OPTIONS if getattr(args, name) is not None]
    outputs.refuse_inputs(files + [("--frames", args.frames)] if args.frames is not None else files, inputs)
    seen: dict[str, str] = {}
    for option, path in files:
        key = str(path.resolve())
        if key in seen:
            raise UserError(f"{option} and {seen[key]} name the same file {path}; give each output its own name")
        seen[key] = option
        outputs.check_new_file(path, args.overwrite, option)
    if args.frames is not None:
        outputs.check_frames_folder(args.frames, args.overwrite, inputs)
