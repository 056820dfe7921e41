"""Render the images in docs/ from the current head, muscles and shaders.

    python scripts/render_docs.py            # everything
    python scripts/render_docs.py views      # only docs/head-views.png and the single views
    python scripts/render_docs.py mouth      # docs/mouth-jaw.png, mouth-pucker.png, mouth-smile.png
    python scripts/render_docs.py expressions wrinkles   # docs/expressions.png, docs/wrinkles.png
    python scripts/render_docs.py eyelids    # docs/eyelids*.png: closing, wink, wide, squeeze, gaze

    python scripts/render_docs.py --out DIR  # into DIR instead of docs/ (to compare two versions)

Each sheet is a row of labelled frames; run it after changing the face, its muscles or the
shaders, then look at the images. Every frame is posed and drawn by the frame composer
(``puppeteer/pipeline``), the path ``render``, ``export`` and the live loop take.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.pipeline.compose import pose_face
from puppeteer.pipeline.headless import HeadlessFace
from puppeteer.render.camera import Camera, box_corners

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


def state_of(levels: dict[str, float]) -> FaceState:
    """A face state holding ``levels`` (control, ``expression:<name>`` or ``au:<AUn>`` -> level)."""
    state = FaceState()
    for name, value in levels.items():
        state.set(name, value)
    return state


def views(rig) -> None:
    with HeadlessFace(rig, (640, 640)) as r:
        frames = []
        for view in ("front", "three-quarter", "side"):
            image = r.image(FaceState(), r.preset(view))
            image.save(DOCS / f"head-{view}.png")
            frames.append((view, image.copy()))
    sheet(frames, DOCS / "head-views.png")


def muscles(rig) -> None:
    names = [n for n in rig.muscles.names if not n.endswith("_left")]
    with HeadlessFace(rig, (360, 360)) as r:
        frames = [("neutral", r.image(FaceState()))]
        for name in names:
            frames.append((name.replace("_right", " (right)"), r.image(state_of({name: 1.0}))))
    sheet(frames, DOCS / "muscles.png", columns=4)


def mouth_close_up(rig, view: str, aspect: float) -> Camera:
    """A camera on the mouth (lips, chin, the lower nose), near and far planes of the whole head."""
    frame = rig.mesh.landmarks
    centre = 0.5 * (frame["mouth_corner_right"] + frame["mouth_corner_left"])
    box = np.array([centre + [-3.6, -3.2, -1.0], centre + [3.6, 2.4, 3.0]])
    camera = Camera.preset(view, box, aspect)
    return dataclasses.replace(camera, radius=15.0)


def pose_sheet(rig, poses: list[tuple[str, dict]], path: Path) -> None:
    """Per pose: the head in front and three-quarter view and a close-up of the mouth."""
    frames = []
    with HeadlessFace(rig, (420, 420)) as r:
        for label, levels in poses:
            posed = r.pose(state_of(levels))
            for name, view in (("front", r.preset("front")), ("three-quarter", r.preset("three-quarter")),
                               ("side", r.preset("side")), ("mouth", mouth_close_up(rig, "front", 1.0))):
                frames.append((f"{label}: {name}", r.image(posed, view)))
    sheet(frames, path, columns=4)


def mouth(rig) -> None:
    pose_sheet(rig, [("jaw_open 0.5", {"jaw_open": 0.5}), ("jaw_open 1", {"jaw_open": 1.0})],
               DOCS / "mouth-jaw.png")
    pose_sheet(rig, [("orbicularis_oris 1 (pucker)", {"orbicularis_oris": 1.0})], DOCS / "mouth-pucker.png")
    smile = {"zygomatic_major_left": 0.9, "zygomatic_major_right": 0.9, "levator_anguli_oris_left": 0.3,
             "levator_anguli_oris_right": 0.3, "jaw_open": 0.15}
    pose_sheet(rig, [("smile, jaw_open 0.15", smile)], DOCS / "mouth-smile.png")


# The contact sheet of docs/expressions.png: each row one view at one intensity, neutral first and
# then the six emotions (issue 19: the six at 0.5 and 1.0, front and three-quarter).
EMOTION_ORDER = ("happiness", "sadness", "surprise", "fear", "anger", "disgust")
EXPRESSION_ROWS = [(view, level) for view in ("front", "three-quarter") for level in (0.5, 1.0)]


def expression_state(intensities: dict[str, float]) -> FaceState:
    return state_of({f"expression:{name}": value for name, value in intensities.items()})


def expressions(rig) -> None:
    frames = []
    with HeadlessFace(rig, (300, 300)) as r:
        for view, level in EXPRESSION_ROWS:
            camera = r.preset(view)
            frames.append((f"neutral, {view}", r.image(expression_state({}), camera)))
            frames += [(f"{name} {level:g}", r.image(expression_state({name: level}), camera))
                       for name in EMOTION_ORDER]
    sheet(frames, DOCS / "expressions.png", columns=1 + len(EMOTION_ORDER))


def close_up(r: HeadlessFace, lo, hi, azimuth=0.0, elevation=0.0) -> Camera:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    cam = Camera(target=(lo + hi) / 2, azimuth=azimuth, elevation=elevation,
                 aspect=r.size[0] / r.size[1], radius=float(np.linalg.norm(hi - lo) / 2))
    return cam.framed(box_corners(lo, hi), 1.02)


def wrinkles(rig) -> None:
    """Forehead wrinkles (surprise), glabella (anger) and cheek bulges (happiness), off and on."""
    shots = [("forehead, surprise", {"surprise": 1.0}, ([-6.0, 3.0, 2.0], [6.0, 9.5, 6.5]), 0.0, 8.0),
             ("between the brows, anger", {"anger": 1.0}, ([-3.2, 2.2, 4.5], [3.2, 6.0, 6.5]), 0.0, 5.0),
             ("cheek, happiness", {"happiness": 1.0}, ([-7.0, -8.0, 1.0], [2.0, 2.0, 7.0]), -35.0, 5.0)]
    frames = []
    with HeadlessFace(rig, (420, 420)) as r:
        for label, e, (lo, hi), azimuth, elevation in shots:
            cam = close_up(r, lo, hi, azimuth, elevation)
            state = expression_state(e)
            for on in (False, True):
                frames.append((f"{label}, wrinkles {'on' if on else 'off'}",
                               r.image(pose_face(rig, state, wrinkles=on), cam)))
    sheet(frames, DOCS / "wrinkles.png", columns=2)


EYELID_POSES = [
    ("neutral", {}),
    ("both eyes closed (blink 1)", {"blink": 1.0}),
    ("wink: right eye closed alone", {"orbicularis_oculi_palpebralis_right": 1.0}),
    ("half closed (palpebralis 0.5)", {f"orbicularis_oculi_palpebralis_{s}": 0.5 for s in ("right", "left")}),
    ("eyes wide (levator 1, AU5)", {f"levator_palpebrae_superioris_{s}": 1.0 for s in ("right", "left")}),
    ("squeeze (orbitalis 1, AU6/7)", {f"orbicularis_oculi_orbitalis_{s}": 1.0 for s in ("right", "left")}),
]
GAZE_POSES = [("gaze left (subject's)", {"gaze_x": 1.0}), ("gaze right", {"gaze_x": -1.0}),
              ("gaze up", {"gaze_y": 1.0}), ("gaze down", {"gaze_y": -1.0})]


def eye_camera(rig, aspect: float, side: str | None = None, azimuth: float = 0.0) -> Camera:
    """A close-up of both eyes (or one) and the brows, framed from the mesh's landmarks."""
    lm = rig.mesh.landmarks
    sides = ("right", "left") if side is None else (side,)
    pts = np.array([lm[f"eye_{s}_{k}"] for s in sides for k in ("inner", "outer", "top", "bottom")]
                   + [lm[f"brow_{s}_{k}"] for s in sides for k in ("inner", "outer")]
                   + [lm[f"cheek_{s}"] for s in sides])
    lo, hi = pts.min(axis=0) - [0.4, 0.4, 0.0], pts.max(axis=0) + [0.4, 0.2, 0.0]
    cam = Camera(target=(lo + hi) / 2.0, azimuth=azimuth, fov_y=14.0, aspect=aspect, radius=15.0)
    return cam.framed(np.array([lo, hi]), margin=1.05)


def posed(rig, renderer, levels, view):
    return renderer.image(state_of(levels), view if isinstance(view, Camera) else renderer.preset(view))


def eyelids(rig) -> None:
    size = (640, 300)
    with HeadlessFace(rig, size) as r:
        close = eye_camera(rig, size[0] / size[1])
        sheet([(label, posed(rig, r, levels, close)) for label, levels in EYELID_POSES],
              DOCS / "eyelids.png", columns=2)
        sheet([(label, posed(rig, r, levels, close)) for label, levels in GAZE_POSES],
              DOCS / "eyelids-gaze.png", columns=2)
    with HeadlessFace(rig, (400, 400)) as r:
        side = eye_camera(rig, 1.0, "right", azimuth=-70.0)
        sheet([(label, posed(rig, r, levels, side)) for label, levels in
               [("neutral, from the side", {})] + GAZE_POSES[2:] + [EYELID_POSES[1], EYELID_POSES[4]]],
              DOCS / "eyelids-side.png", columns=5)
        sheet([(label, posed(rig, r, levels, "front")) for label, levels in EYELID_POSES[1:3] + EYELID_POSES[4:]],
              DOCS / "eyelids-face.png", columns=4)


JOBS = {"views": views, "muscles": muscles, "mouth": mouth, "eyelids": eyelids, "expressions": expressions,
        "wrinkles": wrinkles}

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("jobs", nargs="*", metavar="JOB", help=", ".join(JOBS) + " (default: all)")
    parser.add_argument("--out", type=Path, default=DOCS, help="folder for the images (default docs/)")
    args = parser.parse_args()
    for job in args.jobs:
        if job not in JOBS:
            parser.error(f"unknown job {job!r}; valid: {', '.join(JOBS)}")
    DOCS = args.out
    rig = default_rig(0)
    DOCS.mkdir(parents=True, exist_ok=True)
    for job in (args.jobs or JOBS):
        JOBS[job](rig)
