"""Rendering a take is deterministic; video, PNG and CSV exports hold what the take holds."""

from __future__ import annotations

import csv
import hashlib

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.takes.csvfile import write_csv
from puppeteer.takes.export import export_take
from puppeteer.takes.openface import load_openface
from puppeteer.takes.render import TakeRenderer, frame_count
from tests.takes_support import run_cli

SIZE = (160, 120)


@pytest.fixture(scope="module")
def clip(openface_csv):
    return load_openface(openface_csv)


def hashes(take, start, end, fps=30, aa=None, **options):
    with TakeRenderer(SIZE, aa=aa) as renderer:
        return [hashlib.sha256(raw).hexdigest()
                for _, _, raw in renderer.frames(take, fps, start, end, raw=True, **options)]


@pytest.mark.parametrize("aa", [None, "msaa4"])     # the export's default (fxaa), the window's
def test_rendering_a_take_twice_gives_identical_frames(clip, aa):
    first = hashes(clip, 7.0, 7.6, aa=aa)
    second = hashes(clip, 7.0, 7.6, aa=aa)
    assert first == second
    assert len(set(first)) > len(first) // 2     # and the face does move from frame to frame


@pytest.mark.parametrize("aa", [None, "msaa4"])
def test_the_pipelined_render_and_reused_buffers_give_the_same_frames_as_one_at_a_time(clip, aa):
    pipelined = hashes(clip, 7.0, 7.6, aa=aa, buffers=3)
    assert hashes(clip, 7.0, 7.6, aa=aa) == pipelined
    with TakeRenderer(SIZE, aa=aa) as renderer:
        one_at_a_time = [hashlib.sha256(renderer.render_raw(state)).hexdigest()
                         for state in (renderer_state(clip, 7.0 + i / 30) for i in range(len(pipelined)))]
    assert one_at_a_time == pipelined


def renderer_state(take, t):
    from puppeteer.takes.player import TakePlayer
    return TakePlayer(take).state_at(float(take.times[0]) + t)


def test_the_head_pose_turns_the_view(clip):
    with TakeRenderer(SIZE, samples=0) as renderer:
        state = clip.state(0)
        state.set("head_yaw", 0.0)
        still = renderer.render(state)
        state.set("head_yaw", 0.5)
        turned = renderer.render(state)
    assert np.abs(still.astype(int) - turned).mean() > 1.0


def test_frame_count_covers_both_ends():
    assert frame_count(1.0, 30) == 31 and frame_count(0.0, 60) == 1 and frame_count(0.999999999999, 30) == 31


def test_video_export_has_every_frame_at_the_size(tmp_path, clip):
    import imageio_ffmpeg
    out = tmp_path / "clip.mp4"
    result = export_take(clip, video=out, fps=30, size=SIZE, start=2.0, end=3.0, progress=False)
    assert result.frames == 31 and result.speed > 0
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    frames = [np.frombuffer(f, np.uint8) for f in reader]
    assert tuple(meta["size"]) == SIZE and meta["codec"] == "h264" and len(frames) == 31
    png = tmp_path / "frames"
    export_take(clip, frames=png, fps=30, size=SIZE, start=2.0, end=3.0, progress=False)
    from PIL import Image
    first = np.asarray(Image.open(png / "frame_00000.png")).reshape(-1).astype(int)
    assert len(list(png.glob("frame_*.png"))) == 31
    assert np.abs(first - frames[0].astype(int)).mean() < 4   # the video is the PNG, lossy


def test_export_command_writes_video_frames_and_csv_from_an_openface_file(tmp_path, openface_csv):
    done = run_cli("export", str(openface_csv), "--video", str(tmp_path / "o.mp4"), "--frames", str(tmp_path / "f"),
                   "--csv", str(tmp_path / "o.csv"), "--size", "160x120", "--start", "1", "--end", "1.5")
    assert done.returncode == 0, done.stderr
    assert "x real time" in done.stdout and "100%" in done.stderr   # progress bar to the end
    assert (tmp_path / "o.mp4").stat().st_size > 1000 and len(list((tmp_path / "f").glob("*.png"))) == 16
    again = run_cli("export", str(openface_csv), "--frames", str(tmp_path / "g"), "--size", "160x120",
                    "--start", "1", "--end", "1.5", "--quiet")
    assert again.returncode == 0
    digest = lambda d: [hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(d.glob("*.png"))]  # noqa: E731
    assert digest(tmp_path / "f") == digest(tmp_path / "g")          # deterministic across processes


# The mistakes in this process (the ``cli`` fixture): the command's own words and exit status;
# the command through a fresh interpreter is the test above.
@pytest.mark.parametrize("extra, words", [
    (["--video", "x.mp4", "--size", "161x120"], "even sides"),
    (["--video", "x.avi"], "must name a .mp4"),
    (["--video", "/sys/x.mp4", "--size", "160x120"], "cannot write /sys/x.mp4"),
    (["--fps", "0", "--csv", "x.csv"], "bad --fps"),
    (["--video", "x.mp4", "--aa", "smaa"], "unknown --aa mode 'smaa'"),
    (["--video", "x.mp4", "--samples", "3"], "valid: 0, 2, 4, 8"),
    (["--video", "x.mp4", "--samples", "4", "--aa", "fxaa"], "not both"),
    ([], "nothing to export"),
])
def test_export_mistakes_are_one_line(tmp_path, openface_csv, cli, extra, words):
    done = cli("export", str(openface_csv), *[e if not e.startswith("x.") else str(tmp_path / e) for e in extra])
    assert done.returncode == 2 and words in done.stderr and done.stderr.count("\n") == 1, done.stderr


def test_export_of_a_missing_take_is_one_line(tmp_path, cli, monkeypatch):
    monkeypatch.chdir(tmp_path)
    done = cli("export", "no-such-take.jsonl", "--csv", "x.csv")
    assert done.returncode == 2 and "no such take" in done.stderr and not (tmp_path / "x.csv").exists()


def test_csv_has_one_row_per_frame_and_one_column_per_control(tmp_path, clip):
    write_csv(clip, tmp_path / "c.csv")
    with open(tmp_path / "c.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert clip.timecode is not None                                 # a recorded take is stamped
    assert rows[0] == ["time", "timecode"] + clip.targets
    assert len(rows) == clip.n_frames + 1
    assert [r[1] for r in rows[1:3]] == [str(clip.timecode_at(0)), str(clip.timecode_at(1))]
    values = np.array([[float(x) for x in r[2:]] for r in rows[1:]])
    assert np.array_equal(values, clip.values)                       # exactly, not rounded
    assert np.array_equal(np.array([float(r[0]) for r in rows[1:]]), clip.times - clip.times[0])
    n = write_csv(clip, tmp_path / "m.csv", only_moving=True)
    assert 0 < n <= len(clip.targets)


def test_csv_to_an_unwritable_place_is_one_line(clip):
    with pytest.raises(UserError, match="cannot write"):
        write_csv(clip, "/sys/c.csv")


def test_renderers_and_exports_leak_no_file_or_thread(tmp_path, clip):
    import os
    import threading
    from puppeteer.face.controls import FaceState

    def once(n):
        with TakeRenderer((64, 48)) as renderer:
            renderer.render(FaceState(clip.space))
        export_take(clip, video=tmp_path / f"{n}.mp4", size=(64, 48), end=0.1, progress=False)

    once(0)
    fds, threads = len(os.listdir("/proc/self/fd")), threading.active_count()
    for n in range(1, 4):
        once(n)
    assert len(os.listdir("/proc/self/fd")) == fds and threading.active_count() == threads
