"""docs/live-antialiasing.png: the live default's antialiasing beside 4x MSAA, in 100 % crops.

One frame of the shared OpenFace clip at 1280x720, drawn the way ``puppeteer live`` draws the
face: ``--aa msaa4`` (the live default before), ``--aa fxaa`` (the live default now), and
``--aa fxaa`` at render scale 0.75 upscaled with Catmull-Rom (what a GPU gets) and bilinear
(what a software rasteriser gets), and at 0.5 (the floor of ``--scale auto``), bilinear. Three crops (the cheek's silhouette against the backdrop, the eyes, the lips and
teeth) at 100 % (one pixel a pixel) in the top half, and the same crops magnified 3x without
smoothing below, one row per crop, one column per setting.

    PYTHONPATH=. python3 scripts/render_live_aa.py [--time 7.3] [--out docs/live-antialiasing.png]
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
SETTINGS = (("msaa4", 1.0, None, "msaa4 (before)"), ("fxaa", 1.0, None, "fxaa (default)"),
            ("fxaa", 0.75, "catmull-rom", "scale 0.75 (GPU)"), ("fxaa", 0.75, "bilinear", "0.75 (software)"),
            ("fxaa", 0.5, "bilinear", "0.5 (software)"))
# (label, box in the 1280x720 frame: left, top, right, bottom)
CROPS = (("silhouette", (415, 300, 505, 450)), ("eyes", (505, 225, 780, 300)), ("lips", (580, 395, 715, 480)))
ZOOM_CROPS = (("silhouette", (425, 335, 495, 435)), ("eyelids", (515, 240, 610, 285)), ("lips", (595, 405, 700, 470)))
ZOOM = 3
LABEL = 18
GAP = 4


def frame(take, aa: str, scale: float, upscale: str | None, at: float) -> Image.Image:
    with TakeRenderer((1280, 720), aa=aa) as renderer:
        if upscale is not None:
            renderer.renderer.frames.upscale = upscale
        renderer.renderer.frames.set_scale(scale)
        for _, _, pixels in renderer.frames(take, 30, at, at):
            return Image.fromarray(pixels.copy(), "RGB")
    raise RuntimeError("no frame rendered")


def block(frames: list[Image.Image], crops, zoom: int) -> Image.Image:
    width = max(zoom * (box[2] - box[0]) for _, box in crops)
    heights = [zoom * (box[3] - box[1]) for _, box in crops]
    out = Image.new("RGB", (len(frames) * (width + GAP) - GAP, sum(heights) + GAP * (len(crops) - 1)),
                    (255, 255, 255))
    y = 0
    for (_, box), height in zip(crops, heights):
        for col, image in enumerate(frames):
            crop = image.crop(box)
            out.paste(crop.resize((zoom * crop.width, zoom * crop.height), Image.NEAREST),
                      (col * (width + GAP), y))
        y += height + GAP
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time", type=float, default=7.3, help="take time of the frame (s)")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "live-antialiasing.png")
    args = parser.parse_args()
    take = load_openface(CLIP)
    frames = [frame(take, aa, scale, upscale, args.time) for aa, scale, upscale, _ in SETTINGS]
    actual = block(frames, CROPS, 1)
    zoomed = block(frames, ZOOM_CROPS, ZOOM)
    width = max(actual.width, zoomed.width)
    sheet = Image.new("RGB", (width, 2 * LABEL + actual.height + zoomed.height + GAP), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for blockimage, top, what in ((actual, 0, "100 %"), (zoomed, LABEL + actual.height + GAP, f"{ZOOM}x")):
        column = (blockimage.width + GAP) // len(SETTINGS)
        for col, (_, _, _, label) in enumerate(SETTINGS):
            draw.text((col * column + 4, top + 3), f"{label}, {what}", fill=(0, 0, 0))
        sheet.paste(blockimage, (0, top + LABEL))
    sheet.save(args.out, optimize=True)
    print(f"wrote {args.out} ({sheet.width}x{sheet.height})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
