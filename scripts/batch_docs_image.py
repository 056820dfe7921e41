"""docs/batch.png: a few batch images with their ground-truth landmarks drawn over them.

    python scripts/batch_docs_image.py [--out docs/batch.png]

Runs a small list-design batch through ``puppeteer batch`` itself (in this process), then
reads the metadata table back and marks every landmark where the table says it is: a filled
green dot when visible, a red ring when hidden (behind the head, or inside it: the eyeball
centres and jaw pivots). The pictures are the batch's own files, untouched under the marks.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from PIL import Image, ImageDraw  # noqa: E402

from puppeteer.batch import table  # noqa: E402
from puppeteer.batch.run import run_batch  # noqa: E402

SPEC = """\
[batch]
design = "list"
[factors]
size = "384x384"
[[item]]
expression = "neutral"
[[item]]
"au:AU12" = 1.0
"au:AU6" = 0.7
view = "three-quarter"
[[item]]
expression = "surprise"
head_yaw = -0.35
[[item]]
expression = "happiness"
view = "side"
"""


def mark(image: Image.Image, row: dict) -> Image.Image:
    out = image.convert("RGB")
    draw = ImageDraw.Draw(out)
    names = sorted({k.split(".")[1] for k in row if k.startswith("lm.")})
    for name in names:
        x, y, seen = row[f"lm.{name}.x"], row[f"lm.{name}.y"], row[f"lm.{name}.visible"]
        if seen:
            draw.ellipse((x - 2.5, y - 2.5, x + 2.5, y + 2.5), fill=(40, 230, 60), outline=(0, 60, 0))
        else:
            draw.ellipse((x - 3, y - 3, x + 3, y + 3), outline=(235, 40, 40), width=1)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "batch.png")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        spec = Path(folder) / "docs.toml"
        spec.write_text(SPEC)
        out = Path(folder) / "out"
        summary = run_batch(spec, out, workers=0, progress=False)
        assert summary.complete, summary.lines(out)
        rows = table.read(out / "metadata.parquet")
        tiles = [mark(Image.open(out / r["file"]), r) for r in rows]
    width, height = tiles[0].size
    sheet = Image.new("RGB", (width * len(tiles), height))
    for i, tile in enumerate(tiles):
        sheet.paste(tile, (i * width, 0))
    sheet.save(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
