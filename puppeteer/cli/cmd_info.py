"""``puppeteer info [--json] [--lod N | --face RIGDIR]``: what the face rig is made of.

Vertex and triangle counts, the regions with their first and last vertex (the paper's description
file), sub-region sizes, the muscles with their action units and regions, and every control a
performer can drive. ``--json`` prints the same as one JSON object for scripts.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from puppeteer.cli.options import LODS, add_face_argument, face_rig_from_args
from puppeteer.face import controls as face_controls
from puppeteer.face import rig as face_rig
from puppeteer.face.mesh import REGION_NUMBER


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--lod", type=int, default=0, choices=LODS, help="level of detail (default 0)")
    add_face_argument(parser)


def info_data(rig: face_rig.FaceRig, space: face_controls.ControlSpace) -> dict:
    mesh = rig.mesh
    return {
        "lod": int(mesh.lod),
        "vertices": mesh.n_vertices,
        "triangles": mesh.n_triangles,
        "pairs": rig.n_pairs,
        "regions": [{"number": REGION_NUMBER[name], "name": name, "first": first, "last": last,
                     "count": last - first + 1} for name, (first, last) in mesh.region_ranges.items()],
        "subregions": {name: int(mask.sum()) for name, mask in mesh.subregions.items()},
        "muscles": [{"name": name, "au": list(rig.muscles.au[i]), "regions": rig.muscles.region_names(i)}
                    for i, name in enumerate(rig.muscles.names)],
        "controls": [{"name": c.name, "kind": c.kind, "low": c.low, "high": c.high, "rest": c.rest}
                     for c in space.controls],
        "solved": list(rig.controls),
        "lips": lips_info(rig),
        "expressions": list(space.expressions),
        "action_units": list(space.action_units),
    }


def lips_info(rig: face_rig.FaceRig) -> dict | None:
    """The lip surface and jaw of the rig's mouth stage, if it has one (paper 2.2, 3.4)."""
    from puppeteer.face.mouth import MouthStage
    mouth = next((s for s in rig.stages if isinstance(s, MouthStage)), None)
    if mouth is None:
        return None
    surface = mouth.surface
    error = surface.fit_error[surface.lips]
    return {"grid": [surface.nu, surface.nv], "lip_vertices": int(surface.lips.sum()),
            "hand_over_vertices": int((~surface.lips).sum()),
            "fit_error_cm": {"rms": float(np.sqrt(np.mean(error ** 2))), "max": float(error.max())},
            "jaw_max_angle_deg": float(np.degrees(mouth.jaw.max_angle)),
            "jaw_corner_share": float(mouth.jaw.params.corner_share)}


def print_text(data: dict) -> None:
    print(f"puppeteer face rig, level of detail {data['lod']}")
    print(f"  vertices   {data['vertices']}")
    print(f"  triangles  {data['triangles']}")
    print(f"  muscle-vertex pairs after the cut-off: {data['pairs']}")
    print("regions (first and last vertex):")
    for r in data["regions"]:
        print(f"  {r['number']:>2} {r['name']:<20} {r['first']:>6} .. {r['last']:<6} ({r['count']} vertices)")
    subs = ", ".join(f"{name} {count}" for name, count in data["subregions"].items())
    print(f"sub-regions (vertices): {subs or 'none'}")
    print(f"muscles ({len(data['muscles'])}):")
    for m in data["muscles"]:
        print(f"  {m['name']:<44} {','.join(m['au']) or '-':<8} {', '.join(m['regions'])}")
    print(f"controls ({len(data['controls'])}; * = moved by this rig's solver):")
    solved = set(data["solved"])
    for c in data["controls"]:
        mark = "*" if c["name"] in solved else " "
        print(f" {mark}{c['name']:<44} {c['kind']:<10} [{c['low']:g}, {c['high']:g}] rest {c['rest']:g}")
    lips = data.get("lips")
    if lips:
        e = lips["fit_error_cm"]
        print(f"lips: {lips['grid'][0]} x {lips['grid'][1]} B-spline control grid carrying {lips['lip_vertices']} "
              f"lip vertices (+{lips['hand_over_vertices']} handing over to the skin), rest fit error "
              f"rms {e['rms']:.3f} cm, max {e['max']:.3f} cm")
        print(f"jaw: up to {lips['jaw_max_angle_deg']:.1f} degrees at jaw_open 1, mouth corners "
              f"{lips['jaw_corner_share']:.2f} of it")
    if data["expressions"]:
        print(f"expressions: {', '.join(data['expressions'])}")
    if data["action_units"]:
        print(f"action units: {', '.join(data['action_units'])}")


def run(args: argparse.Namespace) -> int:
    data = info_data(face_rig_from_args(args), face_controls.default_space())
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        print_text(data)
    return 0
