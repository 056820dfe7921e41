"""The output folder of a batch, written so that an interruption never leaves a half-written file.

Layout::

    DIR/images/<id>.png      one image per item (RGBA over a transparent background)
    DIR/rows/<id>.json       its metadata row, written after the image: the item is done
    DIR/metadata.parquet     every row of the run, gathered at the end (and metadata.csv)
    DIR/videos/<id>.mp4      clips with ``video = true``: one per item, made from its frames
                             (``.mov``, ProRes 4444 with alpha, over a transparent background)

Every file is written to a temporary name beside its final one (``.<name>.<pid>.tmp``) and
renamed over it (``os.replace`` is atomic on one filesystem), so a reader, a killed worker or
a full disk leaves either the old file, the new one or a temporary that the next run deletes.
An item counts as done when both its image and its row exist and are complete (``done``); a
rerun skips exactly those.

An item's image and row are not fsynced (``durable=False``): a worker's two fsyncs cost it
5 to 10 ms of waiting per item (2-core machine, ext4 on a virtual disk), about a tenth of a
256x256 image, a core left idle while it waits. A process that is killed or interrupted loses
nothing by it (what it wrote is in the kernel's page cache, and the rename is atomic); only an
operating-system crash or a power cut can leave a renamed file whose data never reached the
disk (empty or cut short), and ``done`` reads the end of every image and row, so such an item
counts as not done and is drawn again. The metadata table and the spec copy are fsynced.
"""

from __future__ import annotations

import io
import json
import os
from pathlib import Path

from puppeteer.errors import UserError

TMP = ".tmp"
PART = ".part"      # a clip video being encoded: .<id>.<pid>.part.mp4 (.mov with alpha)
PNG_END = b"\x00\x00\x00\x00IEND\xaeB`\x82"     # a PNG's last chunk: empty IEND and its CRC
PNG_LEVEL = 3       # zlib level: 2.5x faster to write than PIL's 6 for files ~15 % larger (a
                    # 512x512 face: 0.10 s and 121 kB against 0.24 s and 103 kB, loaded machine)


def write_atomic(path: Path, data: bytes, durable: bool = True) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename; the temporary is removed
    on any error (OSError propagates: a full disk is the caller's to report). ``durable``: the
    data reaches the disk (fsync) before the rename, so a power cut cannot leave an empty file."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}{TMP}")
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            if durable:
                fh.flush()
                os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def png_bytes(image) -> bytes:
    buffer = io.BytesIO()
    image.save(buffer, "PNG", compress_level=PNG_LEVEL)
    return buffer.getvalue()


class Store:
    """The folders of one output directory (created when missing)."""

    def __init__(self, out: Path | str) -> None:
        self.out = Path(out)
        self.images = self.out / "images"
        self.rows = self.out / "rows"

    def prepare(self) -> int:
        """Create the folders and delete temporaries an interrupted run left; how many."""
        try:
            self.images.mkdir(parents=True, exist_ok=True)
            self.rows.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"cannot create {self.out}: {exc.strerror or exc}") from None
        folders = (self.images, self.rows, self.out, self.out / "videos")
        patterns = (f".*{TMP}", f".*{PART}.mp4", f".*{PART}.mov")
        stale = [p for d in folders for pattern in patterns for p in d.glob(pattern)]
        for path in stale:
            path.unlink(missing_ok=True)
        return len(stale)

    def done(self) -> set[str]:
        """Ids of the items whose image and row are both written and complete: the image ends
        with PNG's IEND chunk and the row with its closing brace (12 and 1 bytes read per item:
        a crash of the machine can leave a renamed file that is empty or cut short)."""
        rows = {p.stem for p in self.rows.glob("*.json")}
        images = {p.stem for p in self.images.glob("*.png")}
        return {i for i in rows & images
                if _ends_with(self.images / f"{i}.png", PNG_END) and _ends_with(self.rows / f"{i}.json", b"}")}

    def write_item(self, item_id: str, png: bytes, row: dict) -> None:
        """The image, then the row that marks the item done (neither fsynced: see the module)."""
        write_atomic(self.images / f"{item_id}.png", png, durable=False)
        write_atomic(self.rows / f"{item_id}.json", json.dumps(row).encode(), durable=False)

    def row(self, item_id: str) -> dict:
        return json.loads((self.rows / f"{item_id}.json").read_text())


def _ends_with(path: Path, tail: bytes) -> bool:
    """Whether the file at ``path`` ends with ``tail`` (False for a file too short or gone)."""
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            if fh.tell() < len(tail):
                return False
            fh.seek(-len(tail), os.SEEK_END)
            return fh.read() == tail
    except OSError:
        return False
