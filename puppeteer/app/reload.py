"""Hot reload: notice that the show file or a mapping file was edited, without threads.

The loop asks ``changed()`` a few times a second (``interval``); it compares each file's
(mtime, size, inode) with what it saw last, which is a handful of ``stat`` calls, cheap next to
a frame. Editors that save by writing a new file and renaming it change the inode, which is
caught too; a file that vanishes for a moment (mid-save) counts as changed and the reload then
reports it missing, keeping the old configuration until it is back.
"""

from __future__ import annotations

import os
import time
from pathlib import Path


def _signature(path: Path):
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_mtime_ns, st.st_size, st.st_ino)


class FileWatcher:
    def __init__(self, paths=(), interval: float = 0.25, clock=time.monotonic) -> None:
        self.interval = interval
        self._clock = clock
        self._next = 0.0
        self._seen: dict[Path, object] = {}
        self.watch(paths)

    def watch(self, paths) -> None:
        """Watch exactly ``paths`` from now on (files already watched keep their signature)."""
        paths = [Path(p) for p in paths]
        self._seen = {p: self._seen.get(p, _signature(p)) for p in paths}

    @property
    def paths(self) -> list[Path]:
        return list(self._seen)

    def changed(self, force: bool = False) -> list[Path]:
        """The watched files that changed since the last call (checked every ``interval``)."""
        now = self._clock()
        if not force and now < self._next:
            return []
        self._next = now + self.interval
        out = []
        for path, old in self._seen.items():
            sig = _signature(path)
            if sig != old:
                self._seen[path] = sig
                out.append(path)
        return out

    def touch(self, path: Path) -> None:
        """Take ``path`` as seen in its current state (after the app itself wrote it)."""
        path = Path(path)
        if path in self._seen:
            self._seen[path] = _signature(path)
