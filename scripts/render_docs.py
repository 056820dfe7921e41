"""Render the images in docs/ from the current head, muscles and shaders.

    python scripts/render_docs.py            # everything
    python scripts/render_docs.py views      # only docs/head-views.png and the single views

Each sheet is a row of labelled frames; run it after changing the face, its muscles or the
shaders, then look at the images.
"""

from __future__ import annotations

import sys
from pathlib import Path

from PIL import Image, ImageDraw

from puppeteer.face.rig import default_rig
from puppeteer.render.offscreen import OffscreenRenderer

DOCS = Path(__file__).resolve().parent.parent / "docs"


def sheet(frames: list[tuple[str, Image.Image]], path: Path, columns: int | None = None) -> None:
    columns = columns or len(frames)
    w, h = frames[0][1].size
    rows = (len(frames) + columns - 1) // columns
    out = Image.new("RGB", (columns * w, rows * h))
    for i, (label, image) in enumerate(frames):
        draw = ImageDraw.Draw(image)
        draw.text((10, 10), label, fill=(235, 235, 235))
        out.paste(image, ((i % columns) * w, (i // columns) * h))
    out.save(path)
    print(f"wrote {path}")


def views(rig) -> None:
    with OffscreenRenderer(rig.mesh, (640, 640)) as r:
        frames = []
        for view in ("front", "three-quarter", "side"):
            image = r.render(view=view)
            image.save(DOCS / f"head-{view}.png")
            frames.append((view, image.copy()))
    sheet(frames, DOCS / "head-views.png")


def muscles(rig) -> None:
    names = [n for n in rig.controls if not n.endswith("_left")]
    with OffscreenRenderer(rig.mesh, (360, 360)) as r:
        frames = [("neutral", r.render(view="front"))]
        for name in names:
            v = rig.solve({name: 1.0})
            frames.append((name.replace("_right", " (right)"), r.render(v, rig.normals(v), view="front")))
    sheet(frames, DOCS / "muscles.png", columns=4)


JOBS = {"views": views, "muscles": muscles}

if __name__ == "__main__":
    rig = default_rig(0)
    DOCS.mkdir(exist_ok=True)
    for job in (sys.argv[1:] or JOBS):
        JOBS[job](rig)
