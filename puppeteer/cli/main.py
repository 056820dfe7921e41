"""Entry point of the ``puppeteer`` command.

Each subcommand lives in its own module ``puppeteer.cli.cmd_<name>`` with two functions:
``add_arguments(parser)`` and ``run(args) -> int``. Modules are imported only when their command
runs, so ``puppeteer info`` does not load OpenGL or MIDI. User mistakes raise UserError and are
printed as one line with exit status 2; argparse's own errors are shortened to one line as well.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import NoReturn

from puppeteer.errors import UserError

# name -> one-line help. The module is puppeteer.cli.cmd_<name with - as _>.
COMMANDS: dict[str, str] = {
    "info": "mesh, regions and muscles of the face rig",
    "render": "draw one offscreen frame to a PNG",
    "export": "write the posed mesh (OBJ) or the rig (JSON)",
    "bench": "measure the solver and reproduce the paper's Table 1",
    "simulate": "play a simulated controller through the real MIDI adapter and print the face",
    "devices": "list the MIDI ports (and other controllers) and the profile each matches",
    "live": "perform the face live with controllers in a window (or --offscreen)",
    "record": "record a take (raw events and face states) from devices, headless",
    "play": "play a take, an OpenFace CSV or a MIDI file, in a window with transport or offscreen",
    "rig": "rig any face mesh (OBJ + landmark file) into a RIGDIR for --face",
    "batch": "render a stimulus set (PNG images and a metadata table) from a spec file",
}


class OneLineParser(argparse.ArgumentParser):
    """ArgumentParser whose errors are a single line naming the problem (no usage dump)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def module_for(command: str):
    return importlib.import_module(f"puppeteer.cli.cmd_{command.replace('-', '_')}")


def build_parser() -> OneLineParser:
    parser = OneLineParser(prog="puppeteer", description="Perform a muscle-based 3D face live.")
    from puppeteer import __version__
    parser.add_argument("--version", action="version", version=f"puppeteer {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for name, help_text in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.set_defaults(_command=name)
        # Arguments are added lazily only for the command being run (keeps start-up fast).
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = build_parser()
    # Find the command first, then let its module add its own arguments and parse again.
    command = next((a for a in argv if not a.startswith("-")), None)
    if command in COMMANDS:
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        module = module_for(command)
        module.add_arguments(sub.choices[command])
    args = parser.parse_args(argv)
    if not getattr(args, "_command", None):
        parser.print_help()
        return 2
    try:
        return int(module_for(args._command).run(args) or 0)
    except UserError as exc:
        print(f"puppeteer {args._command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # the reader went away (``puppeteer info | head``): not an error of ours
        import os
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
