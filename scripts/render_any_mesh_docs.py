"""The images of docs/any-mesh.md: the MediaPipe canonical face rigged from its landmarks.

docs/canonical-face.png: neutral, happiness, surprise and a blink, rendered through the same
commands a user runs (``puppeteer rig`` then ``puppeteer render --face``); docs/canonical-regions.png:
its triangles coloured by region (the majority region of their corners), lip vertices white,
brow vertices black.

    PYTHONPATH=. python3 scripts/render_any_mesh_docs.py [--data examples/faces]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from puppeteer.cli.main import main

DOCS = Path(__file__).resolve().parents[1] / "docs"
POSES = (("neutral", []), ("happiness", ["--expression", "happiness=1"]),
         ("surprise", ["--expression", "surprise=1"]), ("blink (eyelids closed)", ["--set", "blink=1"]))
COLOURS = {1: (200, 60, 60), 2: (60, 160, 60), 3: (60, 60, 200), 4: (200, 200, 60), 5: (160, 60, 160),
           6: (240, 120, 120), 7: (120, 230, 120), 8: (120, 120, 250), 9: (250, 250, 140), 10: (220, 140, 220),
           11: (120, 120, 120)}


def sheet(rigdir: Path, work: Path, size=(420, 480)) -> Image.Image:
    out = Image.new("RGB", (size[0] * len(POSES), size[1] + 30), (40, 44, 52))
    draw = ImageDraw.Draw(out)
    for i, (label, args) in enumerate(POSES):
        png = work / f"{i}.png"
        main(["render", "--face", str(rigdir), "--out", str(png), "--size", f"{size[0]}x{size[1]}", *args])
        out.paste(Image.open(png).convert("RGB"), (size[0] * i, 0))
        draw.text((size[0] * i + 10, size[1] + 8), label, fill=(230, 230, 230))
    return out


def regions(rigdir: Path) -> Image.Image:
    from puppeteer.face.anymesh.rigdir import load_rigdir
    mesh, _ = load_rigdir(rigdir)
    image = Image.new("RGB", (700, 800), (30, 30, 30))
    draw = ImageDraw.Draw(image)
    def at(v):
        return (350 + 42 * v[0], 400 - 42 * v[1])
    for t in mesh.triangles:
        draw.polygon([at(mesh.vertices[i]) for i in t], fill=COLOURS[int(np.bincount(mesh.region[t]).argmax())],
                     outline=(0, 0, 0))
    for name, colour in (("upper_lip", (255, 255, 255)), ("lower_lip", (255, 255, 255)), ("eyebrows", (0, 0, 0))):
        for i in np.flatnonzero(mesh.subregions[name]):
            x, y = at(mesh.vertices[i])
            draw.ellipse([x - 3, y - 3, x + 3, y + 3], fill=colour)
    return image


def run() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=Path(__file__).resolve().parents[1] / "examples" / "faces")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as work:
        rigdir = Path(work) / "mp"
        main(["rig", str(args.data / "mediapipe_canonical_face.obj"), "--landmarks",
              str(args.data / "mediapipe_canonical_face.landmarks.toml"), "--out", str(rigdir)])
        sheet(rigdir, Path(work)).save(DOCS / "canonical-face.png")
        regions(rigdir).save(DOCS / "canonical-regions.png")
    print(f"wrote {DOCS / 'canonical-face.png'} and {DOCS / 'canonical-regions.png'}")


if __name__ == "__main__":
    run()
