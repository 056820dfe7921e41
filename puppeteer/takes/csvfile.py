"""A take as CSV: one row per frame, one column per target, for spreadsheets and plotting tools.

The first column is ``time`` (seconds from the take's first frame), then, for a take with a start
timecode, ``timecode`` (each frame's SMPTE timecode, for lining rows up with a DAW or an edit),
then every target in the
take's order (``zygomatic_major_left``, ``expression:happiness``, ``au:AU12`` ...). Floats are
written with ``repr``, so the file holds the recorded levels exactly. ``only_moving`` drops the
columns that stay at one value all take long (handy for wide rigs).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from puppeteer.errors import UserError
from puppeteer.takes.take import Take


def write_csv(take: Take, path: Path | str, only_moving: bool = False) -> int:
    """Write the CSV; returns the number of target columns written."""
    path = Path(path)
    columns = list(range(len(take.targets)))
    if only_moving and take.n_frames:
        columns = [j for j in columns if np.ptp(take.values[:, j]) > 0]
    times = take.times - (take.times[0] if take.n_frames else 0.0)
    stamped = take.timecode is not None
    try:
        with path.open("w", newline="", encoding="utf-8") as fh:
            out = csv.writer(fh)
            out.writerow(["time"] + (["timecode"] if stamped else []) + [take.targets[j] for j in columns])
            for i, (t, row) in enumerate(zip(times.tolist(), take.values[:, columns].tolist())):
                out.writerow([repr(t)] + ([str(take.timecode_at(i))] if stamped else []) + [repr(v) for v in row])
    except OSError as exc:
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None
    return len(columns)
