"""Command-line options shared by the commands that pose the face (render, export).

``--set NAME=LEVEL`` (repeatable, or comma lists ``a=0.5,b=1``) fills a FaceState with control
levels, ``expression:<name>`` and ``au:<AUn>`` intensities; ``--expression happiness=0.8`` and
``--au AU12=1`` are the same with the prefix left out (``--au`` also takes OpenFace's names and
0..5 scale, see puppeteer.face.action_units). All three end in the one FaceState, which the
rig's expression layer resolves, so a command line means what a controller mapping means.
``--combine`` and ``--dc`` pick the combination scheme, ``--no-wrinkles`` leaves the wrinkles
and bulges out. Everything a user can mistype becomes a one-line UserError that names the bad
value and the valid choices (exit status 2 from the CLI).
"""

from __future__ import annotations

import argparse
import math
import sys

from puppeteer.errors import UserError
from puppeteer.face import action_units
from puppeteer.face.controls import ControlSpace, FaceState
from puppeteer.face.solver import COMBINE, DEFAULT_DC

EXAMPLE = "zygomatic_major_right=0.5"
EXAMPLES = {"--set": EXAMPLE, "--expression": "happiness=0.8", "--au": "AU12=1"}
LODS = (0, 1, 2)                   # the default head's levels of detail (--lod)
AU_SCALES = ("auto", "1", "5")     # as for OpenFace takes (puppeteer.takes.openface)


def add_face_argument(parser: argparse.ArgumentParser) -> None:
    """Add --face RIGDIR: pose a face rigged by ``puppeteer rig`` instead of the default head."""
    parser.add_argument("--face", default=None, metavar="RIGDIR",
                        help="a rigged face made by `puppeteer rig` (default: the built-in head)")


def add_output_argument(parser: argparse.ArgumentParser) -> None:
    """Add --output URL (repeatable): send every frame's face to an avatar app (docs/bridge.md)."""
    parser.add_argument("--output", dest="outputs", action="append", default=[], metavar="URL",
                        help="send the face each frame: vmc:[HOST][:PORT] (default 127.0.0.1:39539) or "
                             "osc-out:[HOST][:PORT] (default 127.0.0.1:9001); repeatable")


def outputs_from_args(args: argparse.Namespace, before: tuple = ()) -> tuple:
    """The OutputSpecs of --output, after ``before`` (a show's [[output]]); one given twice is one."""
    from puppeteer.bridge.urls import parse_output
    specs = list(before)
    for url in getattr(args, "outputs", []):
        spec = parse_output(url)
        if spec not in specs:
            specs.append(spec)
    return tuple(specs)


def face_rig_from_args(args: argparse.Namespace, lod: int | None = None):
    """The FaceRig a command poses: --face RIGDIR when given, else the default head at ``lod``
    (``args.lod`` when the command has it). A RIGDIR has one level of detail, its own mesh."""
    from puppeteer.face import rig as face_rig
    face = getattr(args, "face", None)
    if face and (lod or getattr(args, "lod", 0)) not in (0, None, []):
        raise UserError(f"--lod is for the default head; --face {face} has its own mesh (drop --lod)")
    if face:
        from puppeteer.face.anymesh.rigdir import face_rig as rigdir_rig
        return rigdir_rig(face)
    return face_rig.default_rig(getattr(args, "lod", 0) if lod is None else lod)


def add_pose_arguments(parser: argparse.ArgumentParser, au_scale: bool = True) -> None:
    """Add --set, --expression, --au (and --au-scale unless the command has its own, as export
    has for OpenFace takes), --combine, --dc and --no-wrinkles to a command's parser."""
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=LEVEL",
                        help=f"set a face control, expression:<name> or au:<AUn> (repeatable, "
                             f"or comma separated), e.g. {EXAMPLE}")
    parser.add_argument("--expression", dest="expressions", action="append", default=[],
                        metavar="NAME=LEVEL", help="set emotion intensities 0..1 (repeatable, or comma "
                                                   "separated), e.g. happiness=0.8,surprise=0.3")
    parser.add_argument("--au", dest="aus", action="append", default=[], metavar="AUn=LEVEL",
                        help="set FACS action-unit intensities (repeatable, or comma separated), "
                             "e.g. AU12=1,AU6=0.6; OpenFace names (AU12_r) read 0..5")
    if au_scale:
        parser.add_argument("--au-scale", default="auto", choices=AU_SCALES,
                            help="scale of --au levels: auto (default: 0..5 for OpenFace names AUnn_r, "
                                 "else 0..1), 1 (all 0..1) or 5 (all 0..5, OpenFace / FACS A-E)")
    parser.add_argument("--combine", default="parallel", metavar="|".join(COMBINE),
                        help="how muscles are combined (default parallel, the paper's)")
    parser.add_argument("--dc", type=float, default=DEFAULT_DC,
                        help=f"contraction step of the schemes (default {DEFAULT_DC})")
    parser.add_argument("--no-wrinkles", dest="wrinkles", action="store_false",
                        help="leave out the muscles' wrinkles and bulges (paper 4), for comparison")


def split_items(values: list[str], flag: str = "--set") -> list[str]:
    """The NAME=LEVEL items of repeated and comma-separated values of ``flag``."""
    items = []
    for value in values:
        pieces = value.split(",")
        for piece in pieces:
            if not piece.strip():
                raise UserError(f"malformed {flag} value {value!r}: empty item; expected NAME=LEVEL[,NAME=LEVEL...]")
            items.append(piece.strip())
    return items


def parse_item(item: str, flag: str = "--set") -> tuple[str, float]:
    """One NAME=LEVEL item as (name, level); UserError when it is not of that form."""
    name, sep, text = item.partition("=")
    name, text = name.strip(), text.strip()
    try:
        level = float(text)
    except ValueError:
        level = math.nan
    if not sep or not name or not math.isfinite(level):
        raise UserError(f"malformed {flag} item {item!r}: expected NAME=LEVEL with a number, "
                        f"e.g. {EXAMPLES.get(flag, EXAMPLE)}")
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


def apply_expressions(state: FaceState, values: list[str]) -> None:
    """Apply --expression NAME=LEVEL items (emotion intensities 0..1) to ``state``."""
    for item in split_items(values, "--expression"):
        name, level = parse_item(item, "--expression")
        state.space.check_target(f"expression:{name}")
        if not 0.0 <= level <= 1.0:
            raise UserError(f"level {level:g} for expression {name} is outside its range [0, 1]")
        state.set(f"expression:{name}", level)


def apply_action_units(state: FaceState, values: list[str], scale: str = "auto") -> None:
    """Apply --au AUn=LEVEL items to ``state``: 0..1, or 0..5 for ``scale`` "5" (or "auto" and an
    OpenFace name AUn_r)."""
    if scale not in AU_SCALES:
        raise UserError(f"bad --au-scale {scale!r}; valid: {', '.join(AU_SCALES)}")
    for item in split_items(values, "--au"):
        name, level = parse_item(item, "--au")
        au, openface = action_units.canonical(name)
        if au not in state.space.action_units:
            valid = sorted(state.space.action_units, key=lambda a: int("".join(filter(str.isdigit, a)) or 0))
            raise UserError(f"unknown action unit {name!r}; valid: {', '.join(valid)} "
                            f"(OpenFace names such as AU12_r read 0..5)")
        top = action_units.OPENFACE_MAX if scale == "5" or (scale == "auto" and openface) else 1.0
        if not 0.0 <= level <= top:
            hint = " (OpenFace scale)" if top != 1.0 else \
                " (for OpenFace's 0..5 use --au-scale 5)" if 0.0 <= level <= action_units.OPENFACE_MAX else ""
            raise UserError(f"level {level:g} for {name} is outside its range [0, {top:g}]{hint}")
        state.set(f"au:{au}", action_units.from_openface(level) if top != 1.0 else level)


def state_from_args(args: argparse.Namespace, space: ControlSpace) -> FaceState:
    """The FaceState of a command's --set, --expression and --au options (in that order)."""
    state = state_from_items(args.sets, space)
    apply_expressions(state, args.expressions)
    apply_action_units(state, args.aus, args.au_scale)
    return state


def check_combine_argument(scheme: str) -> str:
    if scheme not in COMBINE:
        raise UserError(f"unknown --combine {scheme!r}; valid: {', '.join(COMBINE)}")
    return scheme


def note_undriven(state: FaceState, driven: tuple[str, ...], stream=None) -> None:
    """Say on stderr which controls this rig does not move (yet), instead of ignoring them silently.

    Both the controls set directly and those that the state's expressions and AUs ask for count
    (surprise asks for jaw_open, which only moves once a rig has a jaw stage).
    """
    from puppeteer.face.expressions import expression_layer
    asked = state.as_dict()
    if state.expressions or state.action_units:
        asked.update(expression_layer(state.space).resolved(state))
    undriven = [t for t in asked if ":" not in t and t not in driven]
    if undriven:
        print(f"note: not moved by this rig: {', '.join(undriven)}", file=stream or sys.stderr)


def add_background_argument(parser: argparse.ArgumentParser, live: bool = False) -> None:
    """``--background``: the studio gradient, a solid key colour, or (not in a window) transparent."""
    if live:
        text = ("what is behind the face: studio (default) or a solid colour #rrggbb, e.g. #00ff00 for "
                "a chroma key in OBS window capture")
    else:
        text = ("what is behind the face: studio (default), transparent (RGBA PNG, ProRes 4444 .mov or "
                "VP9 .webm with alpha) or a solid colour #rrggbb (a chroma key such as #00ff00)")
    parser.add_argument("--background", default=None, metavar="studio|transparent|#rrggbb", help=text)
