"""How far the glTF's linear morph targets are from the solved face: the table in docs/takes.md.

An engine shows ``rest + sum(weight_k * target_k)``; puppeteer solves the muscles in parallel
combination, with the lips, lids and jaw as their own stages, which no sum of fixed shapes
reproduces exactly. For a few faces this prints the max and mean vertex distance (cm) between
the two, for the ARKit targets and the per-control targets, and draws solved | ARKit blend |
control blend side by side into docs/gltf-blendshapes.png.

Run: PYTHONPATH=. python scripts/gltf_blend_error.py [--no-image]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from PIL import Image

from puppeteer.face.controls import FaceState, default_space
from puppeteer.face.rig import default_rig
from puppeteer.pipeline.compose import PosedFace
from puppeteer.takes.gltf import GltfScene, blend_error

ROOT = Path(__file__).resolve().parents[1]


def faces(space) -> dict[str, FaceState]:
    out = {}
    for name, setting in (("smile", {"expression:happiness": 1.0}), ("surprise", {"expression:surprise": 1.0}),
                          ("anger", {"expression:anger": 1.0})):
        state = FaceState(space)
        for key, value in setting.items():
            state.set(key, value)
        out[name] = state
    rng = np.random.default_rng(7)
    state = FaceState(space)
    for control in space.controls:
        if control.name.startswith(("gaze", "head")):
            continue
        state.set(control.name, float(rng.uniform(control.rest, control.rest + 0.6 * (control.high - control.rest))))
    out["random pose"] = state
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-image", action="store_true")
    args = parser.parse_args()
    rig, space = default_rig(), default_space()
    scenes = {kind: GltfScene(rig, space, kind) for kind in ("arkit", "controls")}
    print("| face | ARKit targets: max / mean (cm) | control targets: max / mean (cm) |")
    print("|---|---|---|")
    states = faces(space)
    for name, state in states.items():
        cells = ["%.3f / %.4f" % blend_error(scene, state) for scene in scenes.values()]
        print(f"| {name} | {cells[0]} | {cells[1]} |")
    if args.no_image:
        return
    from puppeteer.pipeline.headless import HeadlessFace
    tiles = []
    with HeadlessFace(rig, (320, 320), "front") as face:
        for state in states.values():
            solved = face.pose(state)
            row = [face.image(solved)]
            for scene in scenes.values():
                vertices = scene.blend(scene.weights(state))
                posed = PosedFace(solved.levels.copy(), vertices, rig.normals(vertices),
                                  np.zeros(len(vertices), np.float32), solved.rigid, solved.gaze, solved.head)
                row.append(face.image(posed))
            tiles.append(row)
    sheet = Image.new("RGB", (3 * 320, len(tiles) * 320))
    for r, row in enumerate(tiles):
        for c, image in enumerate(row):
            sheet.paste(image, (c * 320, r * 320))
    out = ROOT / "docs" / "gltf-blendshapes.png"
    sheet.save(out)
    print(f"wrote {out} (rows: {', '.join(states)}; columns: solved, ARKit blend, control blend)")


if __name__ == "__main__":
    main()
