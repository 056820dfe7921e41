"""docs/export-antialiasing.png: the export's antialiasing modes side by side, magnified.

One frame of the shared OpenFace clip at 1280x720, rendered as ``puppeteer export`` does with
``--aa msaa4`` (the live window's, export's before), ``--aa fxaa`` (the export's default) and
``--aa none``; three crops (the cheek's silhouette against the backdrop, an eye's lids, the lips
and teeth) magnified 3x without smoothing, one row per crop, one column per mode.

    PYTHONPATH=. python3 scripts/render_export_aa.py [--time 7.3] [--out docs/export-antialiasing.png]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from PIL import Image, ImageDraw

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from puppeteer.takes.openface import load_openface  # noqa: E402
from puppeteer.takes.render import TakeRenderer  # noqa: E402

CLIP = next((p for p in (ROOT.parent / "shared", ROOT.parent.parent / "shared")
             if (p / "data" / "openface").is_dir()), ROOT.parent / "shared") / "data" / "openface" / "2people_60fps_p0.csv"
MODES = ("msaa4", "fxaa", "none")
# (label, box in the 1280x720 frame: left, top, right, bottom)
CROPS = (("silhouette", (425, 335, 495, 435)), ("eyelids", (515, 240, 610, 285)), ("lips", (595, 405, 700, 470)))
ZOOM = 3
LABEL = 18


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time", type=float, default=7.3, help="take time of the frame (s)")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "export-antialiasing.png")
    args = parser.parse_args()
    take = load_openface(CLIP)
    frames = {}
    for mode in MODES:
        with TakeRenderer((1280, 720), aa=mode) as renderer:
            for _, _, pixels in renderer.frames(take, 30, args.time, args.time):
                frames[mode] = Image.fromarray(pixels.copy(), "RGB")
    width = max(ZOOM * (box[2] - box[0]) for _, box in CROPS)
    heights = [ZOOM * (box[3] - box[1]) for _, box in CROPS]
    gap = 4
    sheet = Image.new("RGB", (len(MODES) * (width + gap) - gap, LABEL + sum(heights) + gap * (len(CROPS) - 1)),
                      (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for col, mode in enumerate(MODES):
        draw.text((col * (width + gap) + 4, 3), f"--aa {mode}" + (" (default)" if mode == "fxaa" else ""),
                  fill=(0, 0, 0))
    y = LABEL
    for (_, box), height in zip(CROPS, heights):
        for col, mode in enumerate(MODES):
            crop = frames[mode].crop(box)
            sheet.paste(crop.resize((ZOOM * crop.width, ZOOM * crop.height), Image.NEAREST),
                        (col * (width + gap), y))
        y += height + gap
    sheet.save(args.out, optimize=True)
    print(f"wrote {args.out} ({sheet.width}x{sheet.height})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
