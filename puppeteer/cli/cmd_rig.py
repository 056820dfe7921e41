"""``puppeteer rig MESH.obj --landmarks L.toml --out RIGDIR``: rig any face mesh (docs/any-mesh.md).

Reads the OBJ and its landmark file, fits the default rig to them (puppeteer.face.anymesh) and
writes RIGDIR atomically; ``--face RIGDIR`` on render, export, live, play and bench then uses it.
Before writing, the rig is built once (all stages) and solved at rest, so a RIGDIR on disk is
one that loads.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("mesh", metavar="MESH.obj", help="the face mesh (Wavefront OBJ)")
    parser.add_argument("--landmarks", required=True, metavar="L.toml",
                        help="landmark file: vertex index (or position) of each named landmark")
    parser.add_argument("--out", required=True, metavar="RIGDIR", help="directory to write the rig to")
    parser.add_argument("--overwrite", action="store_true", help="replace a rig already in RIGDIR")


def run(args: argparse.Namespace) -> int:
    from puppeteer.face.anymesh.fit import rig_face
    from puppeteer.face.anymesh.landmark_file import load_landmarks
    from puppeteer.face.anymesh.obj import load_obj
    from puppeteer.face.anymesh.rigdir import check_out, write_rigdir
    from puppeteer.face.rig import FaceRig
    from puppeteer.face.stages import default_stages
    check_out(args.out, args.overwrite, (args.mesh, args.landmarks))   # before the fit, not after it
    obj = load_obj(args.mesh)
    marks = load_landmarks(args.landmarks)
    face = rig_face(obj.vertices, obj.triangles, marks, str(args.mesh))
    rig = FaceRig(face.mesh, face.muscles, default_stages(face.mesh))
    if not np.allclose(rig.solve({}), rig.mesh.vertices):
        raise RuntimeError("the fitted rig does not rest where its mesh is")
    out = write_rigdir(face, args.out, str(args.mesh), str(args.landmarks), args.overwrite)
    m = face.mesh
    cut = ", ".join(face.openings) or "none (already open)"
    print(f"rigged {args.mesh}: {m.n_vertices} vertices, {m.n_triangles} triangles, {len(face.muscles)} muscles, "
          f"{len(rig.controls)} controls; openings cut: {cut}; scale {face.placement.scale:g} cm/unit"
          f"{' (inferred)' if face.placement.inferred_scale else ''} -> {out}", file=sys.stdout)
    return 0
