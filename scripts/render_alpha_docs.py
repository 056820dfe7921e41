"""docs/alpha-compositing.png: a transparent render composited over white and over black.

The left pair is the whole head; on the right, over white and over black, a crop of the silhouette at the brow and
cheek, where a wrongly premultiplied edge shows as a dark (over white) or light (over black)
fringe. Run: PYTHONPATH=. python scripts/render_alpha_docs.py
"""

from __future__ import annotations

from pathlib import Path

from PIL import Image

from puppeteer.face.controls import FaceState, default_space
from puppeteer.face.rig import default_rig
from puppeteer.pipeline.headless import HeadlessFace
from puppeteer.render.background import parse_backdrop

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    state = FaceState(default_space())
    state.set("expression:happiness", 0.8)
    with HeadlessFace(default_rig(), (480, 480), "three-quarter", samples=0, fxaa=True,
                      backdrop=parse_backdrop("transparent")) as face:
        image = face.image(state)
    image.save(ROOT / "docs" / "alpha-face.png")
    w, h = image.size
    crop_box = (int(w * 0.13), int(h * 0.22), int(w * 0.33), int(h * 0.42))
    side = h // 2
    sheet = Image.new("RGB", (2 * w + side, h), (128, 128, 128))
    for i, colour in enumerate(((255, 255, 255), (0, 0, 0))):
        base = Image.new("RGBA", image.size, colour + (255,))
        base.alpha_composite(image)
        sheet.paste(base.convert("RGB"), (i * w, 0))
        crop = base.crop(crop_box).resize((side, side), Image.NEAREST).convert("RGB")
        sheet.paste(crop, (2 * w, i * side))
    out = ROOT / "docs" / "alpha-compositing.png"
    sheet.save(out)
    print(f"wrote {out} and docs/alpha-face.png")


if __name__ == "__main__":
    main()
