"""The process pool: an interrupted run finished by a rerun with every image exactly once and
the same pictures and rows as one process makes, and a worker that dies retried once, then
reported. (Each pool start builds a rig per worker, so these tests start as few as they can.)"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from puppeteer.batch.design import expand
from puppeteer.batch.run import run_batch
from puppeteer.batch.spec import read_spec
from tests.batch_support import dying_work, pixels, rows_by_id, tiny_spec

ROOT = Path(__file__).resolve().parents[1]


def same_run(a: Path, b: Path) -> None:
    rows_a, rows_b = rows_by_id(a), rows_by_id(b)
    assert rows_a == rows_b
    for row in rows_a.values():
        assert np.array_equal(pixels(a / row["file"]), pixels(b / row["file"]))


def _terminal_sigint() -> None:
    """Ctrl-C as a terminal delivers it: a suite started in the background by a non-interactive
    shell (``.ci/run &``) hands its children SIGINT ignored, and Python then never raises
    KeyboardInterrupt, so the batch would not see the Ctrl-C this test sends."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_interrupted_and_run_again_every_image_is_there_exactly_once(tmp_path, cli):
    spec = tiny_spec(tmp_path, step=0.1, size="32x32")            # 22 items
    planned = [i.id for i in expand(read_spec(spec)).items]
    out = tmp_path / "out"
    command = [sys.executable, "-m", "puppeteer", "batch", str(spec), "--out", str(out), "--no-progress",
               "--workers"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    first = subprocess.Popen(command + ["2"], cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             start_new_session=True, preexec_fn=_terminal_sigint)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list((out / "rows").glob("*.json"))) < 4 and first.poll() is None:
        time.sleep(0.05)
    os.killpg(first.pid, signal.SIGINT)                         # Ctrl-C reaches the whole group
    _, err = first.communicate(timeout=120)
    assert first.returncode == 130, err.decode()
    assert b"interrupted" in err
    done_before = {p.stem for p in (out / "rows").glob("*.json")}
    assert 4 <= len(done_before) < len(planned)
    assert not (out / "metadata.parquet").exists()               # only a complete run has a table
    # the rerun is the same command in this process (the interrupted one above is the batch
    # command's run through a fresh interpreter); its pool still starts its own worker
    second = cli(*command[3:], "1")
    assert second.returncode == 0, second.stderr
    assert f"{len(done_before)} already there" in second.stdout
    images = sorted(p.stem for p in (out / "images").iterdir())
    assert images == sorted(planned)                             # each once, no temporaries
    rows = rows_by_id(out)
    assert sorted(rows) == sorted(planned)
    assert not list(out.rglob("*.tmp"))
    for item_id in planned:
        assert pixels(out / "images" / f"{item_id}.png").shape == (32, 32, 3)
    assert run_batch(spec, tmp_path / "inline", workers=0, progress=False).complete
    same_run(out, tmp_path / "inline")       # the pool's pictures and rows are this process's


def test_a_dead_worker_is_retried_once_then_its_item_is_reported(tmp_path):
    spec = tiny_spec(tmp_path)
    items = [i.id for i in expand(read_spec(spec)).items]
    out = tmp_path / "out"
    out.mkdir()
    (out / f"die-once-{items[0]}").touch()
    (out / f"die-always-{items[-1]}").touch()           # last: its second death ends the run
    summary = run_batch(spec, out, workers=1, progress=False, work=dying_work)
    assert not summary.complete
    assert summary.written == 5
    assert summary.failed == [(items[-1], "its worker process died twice")]
    assert items[0] in summary.retried
    assert (out / "images" / f"{items[0]}.png").exists()
    assert not (out / "images" / f"{items[-1]}.png").exists()
    assert not (out / "metadata.parquet").exists()
    assert any(line.startswith(f"failed: {items[-1]}") for line in summary.lines(out))


def test_an_item_that_kills_its_worker_does_not_fail_the_item_drawn_beside_it(tmp_path):
    # two workers: when one dies, the pool cannot say which of the two items in flight killed
    # it; each is retried alone, so only the item that dies again is reported
    spec = tiny_spec(tmp_path)
    items = [i.id for i in expand(read_spec(spec)).items]
    out = tmp_path / "out"
    out.mkdir()
    (out / f"die-always-{items[0]}").touch()
    (out / f"slow-{items[1]}").touch()                  # still drawing when the first one dies
    summary = run_batch(spec, out, workers=2, progress=False, work=dying_work)
    assert summary.failed == [(items[0], "its worker process died twice")]
    assert summary.written == 5 and not summary.complete
    assert sorted(p.stem for p in (out / "images").iterdir()) == sorted(items[1:])
