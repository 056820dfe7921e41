"""Helpers for the batch tests: tiny specs, a worker that dies on cue, images and tables read back.

``dying_work`` is what a pool worker runs in the worker-death tests: it dies (``os._exit``, as a
crash or the OOM killer would end it) on the items named by marker files in the output folder,
``die-once-<id>`` (removed as it dies, so the retry succeeds) and ``die-always-<id>``, or finds
the disk full on ``disk-full-<id>``, or takes a second longer on ``slow-<id>`` (so it is still
being drawn when a sibling's worker dies); any other item goes through the real ``job.run``.
"""

from __future__ import annotations

import errno
import os
import time
from pathlib import Path

import numpy as np
from PIL import Image

from puppeteer.batch import job as jobs
from puppeteer.batch import table

TINY = """\
[batch]
design = "grid"

[factors]
"au:AU12" = {{ range = [0.0, 1.0], step = {step} }}
view = ["front", "side"]
size = "{size}"
"""


def tiny_spec(folder: Path, step: float = 0.5, size: str = "48x48", name: str = "tiny.toml") -> Path:
    path = folder / name
    path.write_text(TINY.format(step=step, size=size))
    return path


def dying_work(job: jobs.Job) -> jobs.Done:
    out = Path(job.out)
    once = out / f"die-once-{job.item.id}"
    if once.exists():
        once.unlink()
        os._exit(3)
    if (out / f"die-always-{job.item.id}").exists():
        os._exit(3)
    if (out / f"disk-full-{job.item.id}").exists():
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    if (out / f"slow-{job.item.id}").exists():
        time.sleep(1.0)
    return jobs.run(job)


def pixels(path: Path) -> np.ndarray:
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


def rows_by_id(out: Path) -> dict[str, dict]:
    return {r["id"]: r for r in table.read(out / "metadata.parquet")}
