"""Output files that never touch the inputs or anything puppeteer did not create.

Every command that writes a file asks here first, so the rules are one set:

- an output that is one of the inputs (the same file, by inode when both exist) is refused:
  ``export TAKE --csv TAKE`` must not replace the take it reads;
- an existing file is replaced only with ``--overwrite`` (as ``record`` does);
- an output path that is a symbolic link is refused: writing through it would change a file
  somewhere else that the user never named;
- the file is written under a temporary name in the same folder and renamed over the target
  when complete (``replacing``), so an error midway leaves nothing half-written and the old file,
  if any, as it was; a rename replaces a link planted after the check instead of following it.

Only ``errors`` is imported, so every layer may use this.
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from puppeteer.errors import UserError

FRAME_NAME = re.compile(r"^frame_\d{5}\.png$")


def _same(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return os.path.abspath(a) == os.path.abspath(b)


def refuse_inputs(outputs: Iterable[tuple[str, Path | None]], inputs: Iterable[Path | None]) -> None:
    """UserError when an output (``(option, path)``) is one of the inputs or lies inside an input
    folder (a ``--face RIGDIR``)."""
    sources = [Path(p) for p in inputs if p is not None]
    for option, out in outputs:
        if out is None:
            continue
        for source in sources:
            inside = source.is_dir() and os.path.abspath(out).startswith(os.path.abspath(source) + os.sep)
            if _same(Path(out), source) or inside:
                raise UserError(f"{option} {out} would overwrite the input {source}; choose another output name")


def check_new_file(path: Path, overwrite: bool, option: str = "output") -> None:
    """UserError unless ``path`` may be written: not a link, not a folder, not an existing file
    unless ``overwrite``, in a folder that exists."""
    path = Path(path)
    if path.is_symlink():
        raise UserError(f"{option} {path} is a symbolic link; puppeteer does not write through links "
                        "(name the file itself)")
    if path.is_dir():
        raise UserError(f"{option} {path} is a directory; name a file")
    if path.exists() and not overwrite:
        raise UserError(f"{option} {path} exists; choose another name or add --overwrite")
    if not path.parent.is_dir():
        raise UserError(f"cannot write {path}: the folder {path.parent} does not exist ({option})")


def check_frames_folder(folder: Path, overwrite: bool, inputs: Iterable[Path | None] = ()) -> None:
    """UserError unless PNG frames may go into ``folder``: not an existing file, no frames from
    an earlier export unless ``overwrite``, and no input among the names the frames take."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise UserError(f"--frames {folder} exists and is not a folder; name a folder for the PNG frames")
    for source in inputs:
        if source is not None and FRAME_NAME.match(Path(source).name) and _same(Path(source).parent, folder):
            raise UserError(f"--frames {folder} would overwrite the input {source}; choose another folder")
    if folder.is_dir() and not overwrite:
        old = next((p.name for p in folder.iterdir() if FRAME_NAME.match(p.name)), None)
        if old is not None:
            raise UserError(f"--frames {folder} already holds frames ({old}, ...); choose another folder "
                            "or add --overwrite")


def temporary_beside(path: Path) -> Path:
    """A new empty file in ``path``'s folder, hidden, with ``path``'s suffix (FFmpeg picks the
    container by it)."""
    path = Path(path)
    try:
        fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=f".part{path.suffix}", dir=path.parent)
    except OSError as exc:
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None
    os.close(fd)
    return Path(name)


def commit(tmp: Path, path: Path) -> None:
    """Rename the finished ``tmp`` over ``path`` (a link at ``path`` is replaced, not followed)."""
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.chmod(tmp, 0o666 & ~umask)          # mkstemp's 0600 would survive the rename
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None


@contextmanager
def replacing(path: Path | None, overwrite: bool = False, option: str = "output") -> Iterator[Path | None]:
    """Yield a temporary path beside ``path`` to write; rename it over ``path`` when the block ends
    without an error, delete it otherwise. ``None`` passes through (an output not asked for)."""
    if path is None:
        yield None
        return
    path = Path(path)
    check_new_file(path, overwrite, option)
    tmp = temporary_beside(path)
    try:
        yield tmp
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    commit(tmp, path)


def write_bytes_replacing(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` by a temporary file and a rename (for files in a folder the
    caller already checked, such as PNG frames)."""
    path = Path(path)
    tmp = temporary_beside(path)
    try:
        tmp.write_bytes(data)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None
    commit(tmp, path)
