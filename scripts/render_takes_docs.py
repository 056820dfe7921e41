"""Render the docs images of takes: the shared OpenFace clip on the default head.

- ``docs/openface-sheet.png``: a contact sheet of frames of the clip at its blink (AU45) and
  smile (AU12) peaks and in between, each labelled with its time and strongest action units;
- ``docs/openface-clip.mp4``: the first seconds of the clip as a small H.264 video.

    PYTHONPATH=. python3 scripts/render_takes_docs.py [--clip-seconds 8]

The clip is read from ../shared/data/openface/ (never copied into the repository).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont
from scipy.signal import find_peaks

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from puppeteer.takes.export import export_take  # noqa: E402
from puppeteer.takes.openface import load_openface  # noqa: E402
from puppeteer.takes.render import TakeRenderer  # noqa: E402

CLIP = next((p for p in (ROOT.parent / "shared", ROOT.parent.parent / "shared")
             if (p / "data" / "openface").is_dir()), ROOT.parent / "shared") / "data" / "openface" / "2people_60fps_p0.csv"
TILE = (320, 240)
COLUMNS, ROWS = 4, 3


def moments(take) -> list[tuple[float, str]]:
    """The times to show: the smile peak, the strongest blinks, and evenly spaced fill."""
    au45, au12 = take.column("au:AU45"), take.column("au:AU12")
    chosen = [(float(take.times[np.argmax(au12)]), "smile peak (AU12)")]
    blinks, _ = find_peaks(au45, prominence=0.2)
    for i in sorted(blinks, key=lambda i: -au45[i])[:5]:
        chosen.append((float(take.times[i]), "blink (AU45 peak)"))
    fill = np.linspace(0.0, take.duration, COLUMNS * ROWS - len(chosen) + 2)[1:-1]
    chosen += [(float(t), "") for t in fill]
    return sorted(chosen)[:COLUMNS * ROWS]


def label(take, t: float) -> str:
    i = int(np.searchsorted(take.times, t))
    aus = [(take.values[i, j], name[3:]) for j, name in enumerate(take.targets) if name.startswith("au:")]
    top = ", ".join(f"{n} {v:.2f}" for v, n in sorted(aus, reverse=True)[:3] if v > 0.05)
    return top or "neutral"


def contact_sheet(take, out: Path) -> None:
    font = ImageFont.load_default()
    sheet = Image.new("RGB", (TILE[0] * COLUMNS, TILE[1] * ROWS), (20, 20, 24))
    with TakeRenderer(TILE, samples=4) as renderer:
        for n, (t, why) in enumerate(moments(take)):
            state = take.state(int(np.searchsorted(take.times, t)))
            tile = Image.fromarray(np.ascontiguousarray(renderer.render(state)), "RGB")
            draw = ImageDraw.Draw(tile)
            draw.rectangle((0, 0, TILE[0], 30), fill=(0, 0, 0))
            draw.text((6, 2), f"t = {t:5.2f} s  {why}", fill=(255, 255, 255), font=font)
            draw.text((6, 16), label(take, t), fill=(200, 220, 255), font=font)
            sheet.paste(tile, ((n % COLUMNS) * TILE[0], (n // COLUMNS) * TILE[1]))
    sheet.save(out, optimize=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clip-seconds", type=float, default=8.0)
    args = parser.parse_args()
    take = load_openface(CLIP)
    docs = ROOT / "docs"
    contact_sheet(take, docs / "openface-sheet.png")
    print(f"wrote {docs / 'openface-sheet.png'}")
    result = export_take(take, video=docs / "openface-clip.mp4", fps=30, size=(480, 360), end=args.clip_seconds,
                         preset="medium", progress=False)
    size = (docs / "openface-clip.mp4").stat().st_size
    print(f"wrote {docs / 'openface-clip.mp4'} ({result.frames} frames, {size / 1024:.0f} KB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
