"""``puppeteer batch`` end to end (headless GL): the examples at a small --limit, the metadata
table, the landmark ground truth found on the pictures, and a rerun that skips what is done."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from puppeteer.batch import table
from puppeteer.batch.run import run_batch
from puppeteer.cli.main import main
from tests.batch_support import dying_work, pixels, rows_by_id, tiny_spec

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "batch"
SMALL = 1


@pytest.mark.parametrize("name", ["au12_series.toml", "emotion_grid.toml", "random_aus.toml", "smile_clip.toml"])
def test_each_example_runs_at_a_small_limit(tmp_path, name, capsys):
    out = tmp_path / "out"
    spec = EXAMPLES / name
    assert main(["batch", str(spec), "--out", str(out), "--limit", str(SMALL), "--workers", "0",
                 "--no-progress"]) == 0
    rows = table.read(out / "metadata.parquet")
    frames = 10 if name == "smile_clip.toml" else 1
    assert len(rows) == SMALL * frames
    assert {p.name for p in (out / "images").iterdir()} == {f"{r['id']}.png" for r in rows}
    with (out / "metadata.csv").open() as fh:
        assert sum(1 for _ in fh) == len(rows) + 1
    first = pixels(out / rows[0]["file"])
    assert first.shape[:2] == tuple(int(s) for s in rows[0]["size"].split("x"))[::-1]
    assert first.std() > 10                                  # a picture, not a blank
    assert "images written" in capsys.readouterr().out
    if frames > 1:                                           # the clip's video, made from its frames
        import imageio_ffmpeg
        videos = list((out / "videos").iterdir())
        assert [v.name for v in videos] == [f"{rows[0]['id'].rsplit('-', 1)[0]}.mp4"]
        assert imageio_ffmpeg.count_frames_and_secs(str(videos[0]))[0] == frames


def test_rows_hold_the_factors_the_solver_levels_and_the_landmarks(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('[batch]\ndesign = "list"\n[factors]\nsize = "64x64"\n'
                    '[[item]]\n"au:AU12" = 0.8\n[[item]]\nexpression = "surprise"\nintensity = 0.5\n')
    summary = run_batch(spec, tmp_path / "out", workers=0, progress=False)
    assert summary.complete and summary.written == 2
    smile, surprise = table.read(tmp_path / "out" / "metadata.parquet")
    assert smile["au:AU12"] == 0.8 and smile["expression"] is None
    assert smile["level.zygomatic_major_left"] > 0.5 and smile["level.frontalis_inner_left"] == 0.0
    assert surprise["expression"] == "surprise" and surprise["intensity"] == 0.5
    assert surprise["level.frontalis_inner_left"] > 0.0
    for name in ("nose_tip", "chin", "mouth_corner_left"):
        assert 0 <= smile[f"lm.{name}.x"] < 64 and 0 <= smile[f"lm.{name}.y"] < 64
        assert smile[f"lm.{name}.visible"] is True
    assert smile["lm.eye_left_center.visible"] is False          # inside the head


def backdrop(ctx, size):
    from puppeteer.render.background import Background
    from puppeteer.render.context import OffscreenTarget
    with OffscreenTarget(ctx, size, samples=0) as target:
        background = Background(ctx)
        background.draw(target.resolved)
        background.release()
        return target.read_pixels(resolve=False).astype(int)


def test_the_landmarks_are_on_the_face_in_the_pictures(tmp_path, gl_ctx):
    size = 160
    spec = tmp_path / "s.toml"
    spec.write_text(f'[factors]\n"au:AU12" = [0.0, 1.0]\nview = ["front", "side"]\nsize = "{size}x{size}"\n')
    assert run_batch(spec, tmp_path / "out", workers=0, progress=False).complete
    rows = table.read(tmp_path / "out" / "metadata.parquet")
    empty = backdrop(gl_ctx, (size, size))
    names = sorted({k.split(".")[1] for k in rows[0] if k.startswith("lm.")})
    checked = 0
    for row in rows:
        image = pixels(tmp_path / "out" / row["file"]).astype(int)
        assert np.abs(image - empty).max(axis=2).mean() > 1.0          # the backdrop is the same gradient
        for name in names:
            if not row[f"lm.{name}.visible"]:
                continue
            x, y = int(row[f"lm.{name}.x"]), int(row[f"lm.{name}.y"])
            # the face is there: at the landmark's pixel or a neighbour (a landmark on a lid
            # margin falls on the dark lash line, which can come close to the backdrop's grey)
            near = np.s_[max(y - 1, 0):y + 2, max(x - 1, 0):x + 2]
            assert np.abs(image[near] - empty[near]).max() > 12, (row["view"], name)
            checked += 1
    assert checked > 50
    by = {(r["view"], r["au:AU12"]): r for r in rows}
    front, side = by["front", 0.0], by["side", 0.0]
    surface = [n for n in names if "center" not in n and "pivot" not in n]
    assert all(front[f"lm.{n}.visible"] for n in surface)
    assert front["lm.eye_right_outer.x"] < front["lm.nose_tip.x"] < front["lm.eye_left_outer.x"]
    assert front["lm.forehead_top.y"] < front["lm.nose_tip.y"] < front["lm.chin.y"]
    # the side view shows the subject's left: the near eye's corner is seen, the far one hidden
    assert side["lm.eye_left_outer.visible"] and not side["lm.eye_right_outer.visible"]
    # the landmarks follow the skin: a smile pulls the mouth corners apart and up
    smile = by["front", 1.0]

    def width(r):
        return r["lm.mouth_corner_left.x"] - r["lm.mouth_corner_right.x"]

    assert width(smile) > width(front) + 1.0
    assert smile["lm.mouth_corner_left.y"] < front["lm.mouth_corner_left.y"] - 0.5


def test_a_rerun_skips_what_is_done_and_writes_the_rest(tmp_path):
    spec = tiny_spec(tmp_path)
    out = tmp_path / "out"
    first = run_batch(spec, out, limit=2, workers=0, progress=False)
    assert (first.written, first.already, first.complete) == (2, 0, True)
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "images").iterdir()}
    (out / "images" / ".leftover.png.123.tmp").write_bytes(b"half")      # as a killed run leaves
    second = run_batch(spec, out, workers=0, progress=False)
    assert (second.written, second.already, second.complete) == (4, 2, True)
    assert all((out / "images" / n).stat().st_mtime_ns == t for n, t in stamps.items())
    assert not list(out.rglob("*.tmp"))
    assert len(rows_by_id(out)) == 6


def test_an_image_or_row_a_machine_crash_cut_short_is_drawn_again(tmp_path):
    # images and rows are renamed into place without fsync: after a power cut a renamed file
    # can be empty or cut short, and the rerun must not count such an item as done
    spec = tiny_spec(tmp_path)
    out = tmp_path / "out"
    assert run_batch(spec, out, limit=4, workers=0, progress=False).complete
    first, second, third, whole = sorted((out / "images").iterdir())
    stamp = whole.stat().st_mtime_ns
    first.write_bytes(first.read_bytes()[:-5])                  # cut short inside its IEND chunk
    second.write_bytes(b"")
    row = out / "rows" / f"{third.stem}.json"
    row.write_bytes(row.read_bytes()[:-1])                      # a row without its closing brace
    again = run_batch(spec, out, workers=0, progress=False)
    assert (again.written, again.already, again.complete) == (5, 1, True)
    assert whole.stat().st_mtime_ns == stamp                    # the complete item was skipped
    assert len(rows_by_id(out)) == 6
    for image in (first, second, third):
        assert pixels(image).shape == (48, 48, 3)


def test_an_item_that_cannot_be_written_is_reported_and_the_rest_are_written(tmp_path):
    from puppeteer.batch.design import expand
    from puppeteer.batch.spec import read_spec
    spec = tiny_spec(tmp_path)
    items = [i.id for i in expand(read_spec(spec)).items]
    out = tmp_path / "out"
    out.mkdir()
    (out / f"disk-full-{items[2]}").touch()
    summary = run_batch(spec, out, workers=0, progress=False, work=dying_work)
    assert summary.failed == [(items[2], "OSError: [Errno 28] No space left on device")]
    assert summary.written == 5 and not summary.complete
    assert not (out / "metadata.parquet").exists()
    (out / f"disk-full-{items[2]}").unlink()                    # space again: the rerun finishes
    again = run_batch(spec, out, workers=0, progress=False)
    assert (again.written, again.already, again.complete) == (1, 5, True)


def test_a_face_rigged_from_the_mediapipe_mesh_has_its_468_points(tmp_path, gl_ctx):
    from puppeteer.face.anymesh.rigdir import write_rigdir
    from tests.anymesh_support import MP_LANDMARKS, MP_OBJ, mediapipe_face
    face, _ = mediapipe_face()
    write_rigdir(face, tmp_path / "mp-face", str(MP_OBJ), str(MP_LANDMARKS))
    spec = tmp_path / "s.toml"
    spec.write_text('[factors]\nface = "mp-face"\nsize = "96x96"\nview = ["front", "side"]\n')
    assert run_batch(spec, tmp_path / "out", workers=0, progress=False).complete
    front, side = table.read(tmp_path / "out" / "metadata.parquet")
    points = [k[:-2] for k in front if k.startswith("mp.") and k.endswith(".x")]
    assert points == [f"mp.{k}" for k in range(468)]
    lost = [p for p in points if front[f"{p}.x"] != front[f"{p}.x"]]     # NaN: cut for the openings
    assert len(lost) == 8 and not any(front[f"{p}.visible"] for p in lost)
    image, empty = pixels(tmp_path / "out" / front["file"]).astype(int), backdrop(gl_ctx, (96, 96))
    seen = [p for p in points if front[f"{p}.visible"]]
    assert len(seen) > 400                                      # a face mesh seen from the front
    face = np.abs(image - empty).max(axis=2) > 12
    own = [face[int(front[f"{p}.y"]), int(front[f"{p}.x"])] for p in seen]
    near = [face[max(int(front[f"{p}.y"]) - 1, 0):int(front[f"{p}.y"]) + 2,
                 max(int(front[f"{p}.x"]) - 1, 0):int(front[f"{p}.x"]) + 2].any() for p in seen]
    assert all(near)                       # the mask's open edge can fall between two pixels
    assert sum(own) >= 0.99 * len(seen)
    assert sum(side[f"{p}.visible"] for p in points) < len(seen)      # a profile hides the far side


def test_items_of_different_renderers_in_one_worker_keep_their_own_iris(tmp_path):
    # two sizes, two irises (changing fastest): four renderers in one thread, used in turn
    spec = tmp_path / "s.toml"
    spec.write_text('[factors]\nsize = ["200x200", "160x160"]\n"au:AU12" = [0.0, 0.5]\n'
                    'iris = ["blue", "brown"]\n')
    assert run_batch(spec, tmp_path / "out", workers=0, progress=False).complete
    for row in table.read(tmp_path / "out" / "metadata.parquet"):
        image = pixels(tmp_path / "out" / row["file"]).astype(int)
        x, y = int(row["lm.eye_left_center.x"]), int(row["lm.eye_left_center.y"])
        r, g, b = image[y - 3:y + 4, x - 3:x + 4].reshape(-1, 3).mean(axis=0)
        assert (b > r) if row["iris"] == "blue" else (r > b + 10), (row["iris"], row["size"], (r, g, b))


def test_an_item_drawn_after_the_thread_drew_in_another_context_is_the_same_picture():
    # The batch keeps one GL context per thread; the thread may have made another context current
    # since (an app that renders beside the batch). The item must be drawn in the batch's context
    # all the same, and the other context must still draw right when entered again. On a thread
    # of the test's own, so that the contexts current on the test process's thread stay as they are.
    from concurrent.futures import ThreadPoolExecutor

    from puppeteer.batch import factors as known
    from puppeteer.batch.frame import render_item
    from puppeteer.render.context import headless_context

    def body():
        item = dict(known.defaults(), size="64x64", **{"au:AU12": 0.5})
        first = render_item(item).image
        other = headless_context()
        with other:
            scratch = other.simple_framebuffer((8, 8))
            scratch.use()
            scratch.clear(1.0, 0.0, 0.0, 1.0)
            again = render_item(item).image
        with other:
            red = scratch.read(components=3)[:3]
            scratch.release()
        other.release()
        return first, again, red

    with ThreadPoolExecutor(max_workers=1) as thread:
        first, again, red = thread.submit(body).result()
    assert np.array_equal(first, again)
    assert red == bytes([255, 0, 0])
