"""Command-line options shared by the commands that pose the face (render, export).

``--set NAME=LEVEL`` (repeatable, or comma lists ``a=0.5,b=1``) fills a FaceState, ``--combine``
and ``--dc`` pick the combination scheme. Everything a user can mistype becomes a one-line
UserError that names the bad value and the valid choices (exit status 2 from the CLI).
"""

from __future__ import annotations

import argparse
import math
import sys

from puppeteer.errors import UserError
from puppeteer.face.controls import ControlSpace, FaceState
from puppeteer.face.solver import COMBINE, DEFAULT_DC

EXAMPLE = "zygomatic_major_right=0.5"


def add_pose_arguments(parser: argparse.ArgumentParser) -> None:
    """Add --set, --combine and --dc to a command's parser."""
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=LEVEL",
                        help=f"set a face control, expression:<name> or au:<AUn> (repeatable, "
                             f"or comma separated), e.g. {EXAMPLE}")
    parser.add_argument("--combine", default="parallel", metavar="|".join(COMBINE),
                        help="how muscles are combined (default parallel, the paper's)")
    parser.add_argument("--dc", type=float, default=DEFAULT_DC,
                        help=f"contraction step of the schemes (default {DEFAULT_DC})")


def split_items(values: list[str]) -> list[str]:
    """The NAME=LEVEL items of repeated and comma-separated --set values."""
    items = []
    for value in values:
        pieces = value.split(",")
        for piece in pieces:
            if not piece.strip():
                raise UserError(f"malformed --set value {value!r}: empty item; expected NAME=LEVEL[,NAME=LEVEL...]")
            items.append(piece.strip())
    return items


def parse_item(item: str) -> tuple[str, float]:
    """One NAME=LEVEL item as (name, level); UserError when it is not of that form."""
    name, sep, text = item.partition("=")
    name, text = name.strip(), text.strip()
    try:
        level = float(text)
    except ValueError:
        level = math.nan
    if not sep or not name or not math.isfinite(level):
        raise UserError(f"malformed --set item {item!r}: expected NAME=LEVEL with a number, e.g. {EXAMPLE}")
    return name, level


def state_from_items(values: list[str], space: ControlSpace) -> FaceState:
    """A FaceState with every --set item applied; names and ranges checked against ``space``."""
    state = FaceState(space)
    for item in split_items(values):
        name, level = parse_item(item)
        target = space.check_target(name)
        if ":" in target:
            low, high = 0.0, 1.0
        else:
            control = space.control(target)
            low, high = control.low, control.high
        if not low <= level <= high:
            raise UserError(f"level {level:g} for {name} is outside its range [{low:g}, {high:g}]")
        state.set(target, level)
    return state


def check_combine_argument(scheme: str) -> str:
    if scheme not in COMBINE:
        raise UserError(f"unknown --combine {scheme!r}; valid: {', '.join(COMBINE)}")
    return scheme


def note_undriven(state: FaceState, driven: tuple[str, ...], stream=None) -> None:
    """Say on stderr which set targets this rig does not move (yet), instead of ignoring them silently."""
    undriven = [t for t in state.as_dict() if t not in driven]
    if undriven:
        print(f"note: not moved by this rig: {', '.join(undriven)}", file=stream or sys.stderr)
