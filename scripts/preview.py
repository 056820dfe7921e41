"""Dev preview of the renderer on the default head: the three views and a gaze sheet.

    PYTHONPATH=. python3 scripts/preview.py                 # PNGs into /tmp/puppeteer-preview
    PYTHONPATH=. python3 scripts/preview.py --out docs      # the docs/render-*.png images
    PYTHONPATH=. python3 scripts/preview.py --iris blue --size 900

Writes render-front.png, render-three-quarter.png, render-side.png and render-gaze.png (close-ups
of both eyes looking left, right, up, down and converging on a near point). Look at them after
changing shaders, lights or eyes.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from PIL import Image, ImageDraw

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from puppeteer.face.controls import FaceState  # noqa: E402
from puppeteer.face.rig import default_rig  # noqa: E402
from puppeteer.pipeline.headless import HeadlessFace  # noqa: E402
from puppeteer.render import VIEWS, Camera  # noqa: E402

GAZES = (("ahead", (0.0, 0.0), None), ("gaze left (+x)", (1.0, 0.0), None),
         ("gaze right (-x)", (-1.0, 0.0), None), ("gaze up", (0.0, 1.0), None),
         ("gaze down", (0.0, -1.0), None), ("look at 20 cm", (0.0, 0.0), "near"))


def eyes_camera(mesh, aspect: float) -> Camera:
    """A close-up of both eyes from the front."""
    centre = (mesh.landmarks["eye_right_center"] + mesh.landmarks["eye_left_center"]) / 2
    return Camera(target=centre + [0.0, 0.0, 2.0], distance=32.0, fov_y=12.0, aspect=aspect, radius=20.0)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("/tmp/puppeteer-preview"))
    parser.add_argument("--size", type=int, default=720, help="side of the square view images")
    parser.add_argument("--iris", default=None, help="iris colour from configs/face/eyes.toml")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rig = default_rig(0)
    mesh = rig.mesh
    with HeadlessFace(rig, (args.size, args.size), iris=args.iris) as renderer:
        for view in VIEWS:
            path = args.out / f"render-{view}.png"
            renderer.image(FaceState(), renderer.preset(view)).save(path)
            print(f"wrote {path}")
    tile = (args.size // 2, args.size // 4)
    centre = (mesh.landmarks["eye_right_center"] + mesh.landmarks["eye_left_center"]) / 2
    near = centre + [0.0, 0.0, 20.0]
    sheet = Image.new("RGB", (tile[0] * 2, tile[1] * 3))
    with HeadlessFace(rig, tile, iris=args.iris) as renderer:
        camera = eyes_camera(mesh, tile[0] / tile[1])
        for i, (label, gaze, target) in enumerate(GAZES):
            state = FaceState()
            state.set("gaze_x", gaze[0])
            state.set("gaze_y", gaze[1])
            image = renderer.image(state, camera, look_at=near if target else None)
            ImageDraw.Draw(image).text((8, 6), label, fill=(235, 235, 235))
            sheet.paste(image, ((i % 2) * tile[0], (i // 2) * tile[1]))
    path = args.out / "render-gaze.png"
    sheet.save(path)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
