"""``puppeteer export``: the posed mesh as OBJ, or the whole rig as JSON, for other tools.

``--obj FILE.obj [--set NAME=LEVEL ...] [--expression ...] [--au ...] [--combine ...]`` writes the
face as posed by the solver, with vertex normals and one group per region (a triangle belongs to
the region most of its corners are in), so Blender shows the paper's regions as separate parts.
Corners at the wrinkles' inner feet get normals of their own (the shading fix of paper 4, as the
renderer does it): OBJ faces index normals per corner, so no vertex has to be split. ``--rig FILE.json`` writes
mesh, regions and muscles in the schema of docs/rig-json.md. Both may be given at once.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from puppeteer.cli import options
from puppeteer.cli.cmd_info import LODS
from puppeteer.errors import UserError
from puppeteer.face import controls as face_controls
from puppeteer.face import geometry
from puppeteer.face import rig as face_rig
from puppeteer.face.mesh import REGIONS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--obj", type=Path, metavar="FILE.obj", help="write the posed mesh as Wavefront OBJ")
    parser.add_argument("--rig", type=Path, metavar="FILE.json", help="write mesh, regions and muscles as JSON")
    parser.add_argument("--lod", type=int, default=0, choices=LODS, help="level of detail (default 0)")
    options.add_pose_arguments(parser)


def triangle_regions(region: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(M,) region of each triangle: the one shared by two or three corners, else the lowest."""
    r = region[triangles].astype(np.int64)
    majority = np.where((r[:, 0] == r[:, 1]) | (r[:, 0] == r[:, 2]), r[:, 0],
                        np.where(r[:, 1] == r[:, 2], r[:, 1], r.min(axis=1)))
    return majority


def obj_text(vertices: np.ndarray, normals: np.ndarray, triangles: np.ndarray, region: np.ndarray,
             header: list[str], facets: np.ndarray | None = None) -> str:
    """The OBJ document; ``facets`` (N,) gives the triangles around wrinkle feet corner normals."""
    lines = [f"# {h}" for h in header] + ["o puppeteer_face"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in vertices]
    lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in normals]
    normal_index = triangles + 1
    if facets is not None and np.any(facets > 0):
        touched = np.flatnonzero((facets[triangles] > 0).any(axis=1))
        own = geometry.corner_normals(vertices, triangles[touched], normals, facets).reshape(-1, 3)
        lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in own]
        normal_index[touched] = len(normals) + 1 + np.arange(len(own)).reshape(-1, 3)
    groups = triangle_regions(region, triangles)
    for number, name in REGIONS.items():
        pick = groups == number
        if pick.any():
            lines.append(f"g {name}")
            lines += [f"f {a}//{na} {b}//{nb} {c}//{nc}"
                      for (a, b, c), (na, nb, nc) in zip(triangles[pick] + 1, normal_index[pick])]
    return "\n".join(lines) + "\n"


def write(path: Path, text: str) -> None:
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None


def run(args: argparse.Namespace) -> int:
    if args.obj is None and args.rig is None:
        raise UserError("nothing to export; give --obj FILE.obj and/or --rig FILE.json")
    options.check_combine_argument(args.combine)
    state = options.state_from_args(args, face_controls.default_space())
    rig = face_rig.default_rig(args.lod)
    if args.obj is not None:
        posed = rig.frame(state, args.combine, dc=args.dc, wrinkles=args.wrinkles)
        options.note_undriven(state, rig.controls)
        levels = ", ".join(f"{k}={v:g}" for k, v in state.as_dict().items()) or "neutral"
        wrinkles = "on" if args.wrinkles else "off"
        header = ["puppeteer posed face", f"level of detail {rig.mesh.lod}, combine {args.combine}, dc {args.dc:g}, "
                  f"wrinkles {wrinkles}",
                  f"levels: {levels}", "units cm, +y up, +z out of the face, subject's right at -x"]
        write(args.obj, obj_text(posed.vertices, posed.normals, rig.mesh.triangles, rig.mesh.region, header,
                                 posed.facets))
        print(f"wrote {args.obj} ({rig.mesh.n_vertices} vertices, {rig.mesh.n_triangles} triangles)")
    if args.rig is not None:
        write(args.rig, json.dumps(face_rig.rig_document(rig)))
        print(f"wrote {args.rig} ({rig.mesh.n_vertices} vertices, {len(rig.muscles)} muscles)")
    return 0
