"""A clip's frames as one video per item (``[clip] video = true``), after the frames exist.

The frames are rendered like any other items, on any worker, and are the ground truth (each has
its row); the video is made from them by the client once every frame is written, through the
export's own encoder (``takes.video.VideoWriter``, imageio-ffmpeg): H.264 in ``.mp4``, or for
an item over a transparent background ProRes 4444 with alpha in ``.mov`` (H.264 has no alpha;
the export writes the same codec for ``--background transparent``). It is encoded under a
temporary name and renamed into place, so a rerun makes exactly the videos that are missing.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from PIL import Image

from puppeteer.batch.design import Item
from puppeteer.batch.store import PART, Store



def base_of(item: Item) -> str:
    return item.id.rsplit("-", 1)[0]


def has_alpha(item: Item) -> bool:
    return item.factors["background"] == "transparent"


def video_path(store: Store, base: str, alpha: bool = False) -> Path:
    return store.out / "videos" / f"{base}{'.mov' if alpha else '.mp4'}"


def write_videos(items: list[Item], store: Store, fps: float) -> int:
    """One MP4 per clip item whose video is missing; how many were written."""
    from puppeteer.takes.video import VideoWriter
    clips: dict[str, list[Item]] = {}
    for item in items:
        clips.setdefault(base_of(item), []).append(item)
    written = 0
    for base, frames in clips.items():
        alpha = has_alpha(frames[0])
        path = video_path(store, base, alpha)
        if path.exists():
            continue
        path.parent.mkdir(exist_ok=True)
        tmp = path.with_name(f".{base}.{os.getpid()}{PART}{path.suffix}")
        with Image.open(store.out / frames[0].file) as first:
            size = first.size
        writer = VideoWriter(tmp, size, fps, alpha=alpha, straight=True)
        mode = "RGBA" if alpha else "RGB"
        try:
            for frame in sorted(frames, key=lambda i: i.frame or 0):
                with Image.open(store.out / frame.file) as image:
                    writer.write(np.ascontiguousarray(np.asarray(image.convert(mode))[::-1]).tobytes())
            writer.close()
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)
        written += 1
    return written
