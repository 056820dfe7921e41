"""The batch's ARKit columns and its backgrounds (headless GL): 52 ``arkit_<shape>`` weights in
every row of both tables, RGBA pictures over a transparent background (and alpha clip videos),
a key colour exactly where the face is not."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from puppeteer.batch import table
from puppeteer.batch.run import run_batch
from puppeteer.face.arkit import ARKIT_SHAPES
from tests.batch_support import pixels

COLUMNS = [f"arkit_{name}" for name in ARKIT_SHAPES]


def test_rows_hold_the_52_arkit_weights_of_the_item(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('[batch]\ndesign = "list"\n[factors]\nsize = "48x48"\n'
                    '[[item]]\n"au:AU12" = 0.8\njaw_open = 0.3\n'
                    '[[item]]\nexpression = "neutral"\n'
                    '[[item]]\nexpression = "surprise"\nintensity = 0.5\n')
    out = tmp_path / "out"
    assert run_batch(spec, out, workers=0, progress=False).complete
    smile, neutral, surprise = table.read(out / "metadata.parquet")
    assert [k for k in smile if k.startswith("arkit_")] == COLUMNS          # all 52, Apple's order
    # jawOpen is jaw_open; mouthSmileLeft is the left zygomatic major plus half the left levator
    # anguli oris (configs/arkit.toml), read from the levels the solver got in the same row
    assert smile["arkit_jawOpen"] == pytest.approx(0.3)
    expected = smile["level.zygomatic_major_left"] + 0.5 * smile["level.levator_anguli_oris_left"]
    assert smile["arkit_mouthSmileLeft"] == pytest.approx(min(expected, 1.0)) and expected > 0.5
    assert smile["arkit_mouthSmileRight"] == pytest.approx(smile["arkit_mouthSmileLeft"])
    assert smile["arkit_eyeBlinkLeft"] == 0.0 and smile["arkit_browInnerUp"] == 0.0
    assert all(neutral[c] == 0.0 for c in COLUMNS)
    assert surprise["arkit_browInnerUp"] > 0.2 and surprise["arkit_eyeWideLeft"] > 0.2
    assert surprise["arkit_mouthSmileLeft"] == 0.0
    assert all(0.0 <= r[c] <= 1.0 for r in (smile, neutral, surprise) for c in COLUMNS)
    with (out / "metadata.csv").open() as fh:                                # the CSV beside it
        by_id = {r["id"]: r for r in csv.DictReader(fh)}
    for row in (smile, neutral, surprise):
        assert [float(by_id[row["id"]][c]) for c in COLUMNS] == pytest.approx([row[c] for c in COLUMNS])
    stored = json.loads((out / "rows" / f"{smile['id']}.json").read_text())   # and the row a rerun reads
    assert stored["arkit_mouthSmileLeft"] == smile["arkit_mouthSmileLeft"]


def test_a_clip_ramps_the_arkit_weights_with_the_levels(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('[factors]\njaw_open = 0.6\nsize = "32x32"\n[clip]\nonset = 2\napex = 1\noffset = 1\n')
    assert run_batch(spec, tmp_path / "out", workers=0, progress=False).complete
    rows = sorted(table.read(tmp_path / "out" / "metadata.parquet"), key=lambda r: r["frame"])
    assert [r["arkit_jawOpen"] for r in rows] == pytest.approx([0.6 * r["ramp"] for r in rows])
    assert [r["ramp"] for r in rows] == [0.0, 0.5, 1.0, 0.0]


def test_a_transparent_background_gives_rgba_pictures_with_the_face_opaque(tmp_path):
    size = 96
    spec = tmp_path / "s.toml"
    spec.write_text(f'[factors]\nsize = "{size}x{size}"\nview = ["front", "three-quarter"]\n'
                    'antialias = ["msaa", "fxaa"]\nbackground = ["transparent", "studio"]\n')
    out = tmp_path / "out"
    assert run_batch(spec, out, workers=0, progress=False).complete
    rows = {(r["view"], r["antialias"], r["background"]): r for r in table.read(out / "metadata.parquet")}
    for view, antialias in [(v, a) for v in ("front", "three-quarter") for a in ("msaa", "fxaa")]:
        clear, studio = rows[view, antialias, "transparent"], rows[view, antialias, "studio"]
        with Image.open(out / clear["file"]) as image:
            assert image.mode == "RGBA"
            rgba = np.asarray(image)
        alpha = rgba[..., 3]
        assert [alpha[0, 0], alpha[0, -1], alpha[-1, 0], alpha[-1, -1]] == [0, 0, 0, 0]
        assert (rgba[alpha == 0, :3] == 0).all()                 # nothing behind the face: clear black
        seen = [n[3:-8] for n in clear if n.startswith("lm.") and n.endswith(".visible") and clear[n]]
        assert len(seen) > 20
        # the face is where its landmarks are, opaque except on the silhouette (the far eye's
        # corner in a turned view covers part of its pixel)
        cover = {n: alpha[int(clear[f"lm.{n}.y"]), int(clear[f"lm.{n}.x"])] for n in seen}
        # a landmark on the silhouette may lie a fraction of a pixel beside the pixels it covers
        # (the far cheek in the three-quarter view): some cover at its pixel or a neighbour
        near = {n: alpha[max(int(clear[f"lm.{n}.y"]) - 1, 0):int(clear[f"lm.{n}.y"]) + 2,
                         max(int(clear[f"lm.{n}.x"]) - 1, 0):int(clear[f"lm.{n}.x"]) + 2].max() for n in seen}
        assert all(a > 0 for a in near.values()), (view, antialias, near)
        assert cover["nose_tip"] == 255 and sum(a == 255 for a in cover.values()) >= 0.9 * len(seen)
        assert 0.15 < (alpha == 255).mean() < 0.9
        # the same face over the studio backdrop: identical wherever the face covers the pixel
        # (FXAA finds the silhouette by its contrast with what is behind, so near the edge, and
        # along it as far as its search runs, it blends differently over clear black)
        drawn = pixels(out / studio["file"]).astype(int)
        inside = alpha == 255
        if antialias == "fxaa":
            inside = ndimage.binary_erosion(inside, iterations=4)
        diff = np.abs(rgba[inside, :3].astype(int) - drawn[inside]).max(axis=1)
        if antialias == "msaa":
            assert diff.max() <= 1
        else:
            assert (diff <= 1).mean() > 0.995 and diff.max() <= 8
        assert {k: v for k, v in clear.items() if k.startswith(("lm.", "arkit_", "level."))} == \
            {k: v for k, v in studio.items() if k.startswith(("lm.", "arkit_", "level."))}


def test_a_key_colour_is_exactly_that_colour_around_the_face(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('[factors]\nsize = "64x64"\nbackground = "#00FF00"\nantialias = "fxaa"\n')
    out = tmp_path / "out"
    assert run_batch(spec, out, workers=0, progress=False).complete
    (row,) = table.read(out / "metadata.parquet")
    assert row["background"] == "#00ff00"                       # one spelling, one id
    image = pixels(out / row["file"])
    assert image.shape == (64, 64, 3)
    assert (image[0, 0] == (0, 255, 0)).all() and (image[-1, -1] == (0, 255, 0)).all()
    nose = image[int(row["lm.nose_tip.y"]), int(row["lm.nose_tip.x"])].astype(int)
    assert nose[0] > nose[1]                                     # skin, not the key


def test_a_clip_over_a_transparent_background_is_a_video_with_alpha(tmp_path):
    import imageio_ffmpeg
    spec = tmp_path / "s.toml"
    spec.write_text('[factors]\n"au:AU12" = 1.0\nsize = "48x48"\nbackground = "transparent"\n'
                    '[clip]\nonset = 1\napex = 1\noffset = 1\nvideo = true\n')
    out = tmp_path / "out"
    summary = run_batch(spec, out, workers=0, progress=False)
    assert summary.complete and summary.videos == 1
    rows = sorted(table.read(out / "metadata.parquet"), key=lambda r: r["frame"])
    (video,) = (out / "videos").iterdir()
    assert video.name == f"{rows[0]['id'].rsplit('-', 1)[0]}.mov"            # H.264 has no alpha
    reader = imageio_ffmpeg.read_frames(str(video), pix_fmt="rgba", bpp=4)
    meta = next(reader)
    decoded = [np.frombuffer(f, np.uint8).reshape(48, 48, 4) for f in reader]
    assert "yuva" in meta.get("pix_fmt", "yuva") and len(decoded) == 3
    with Image.open(out / rows[1]["file"]) as image:
        apex = np.asarray(image).astype(int)
    assert decoded[1][0, 0, 3] <= 2 and apex[0, 0, 3] == 0
    face = apex[..., 3] == 255
    assert face.mean() > 0.15
    assert np.abs(decoded[1][face].astype(int) - apex[face]).max() <= 8       # ProRes kept both
    assert not list(out.rglob("*.part.*"))
