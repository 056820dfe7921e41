"""Hot reload: notice that the show file or a mapping file was edited, and load it off the frame.

The loop asks ``changed()`` a few times a second (``interval``); it compares each file's
(mtime, size, inode) with what it saw last, which is a handful of ``stat`` calls, cheap next to
a frame. Editors that save by writing a new file and renaming it change the inode, which is
caught too; a file that vanishes for a moment (mid-save) counts as changed and the reload then
reports it missing, keeping the old configuration until it is back. A file that was there and is
now empty is looked at again at the next check rather than loaded: saving with truncate-then-
write passes through an empty file, which would load as a mapping without bindings (a soak
caught the face losing its slider box that way for a moment). ``BackgroundLoader`` then
reads and validates the edited files on a thread of its own.
"""

from __future__ import annotations

import os
import threading
import time
from typing import Any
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
                if sig is not None and sig[1] == 0 and old is not None:
                    continue      # truncated and not yet written: an editor mid-save, look again
                self._seen[path] = sig
                out.append(path)
        return out

    def touch(self, path: Path) -> None:
        """Take ``path`` as seen in its current state (after the app itself wrote it)."""
        path = Path(path)
        if path in self._seen:
            self._seen[path] = _signature(path)


class BackgroundLoader:
    """Reads and validates edited files on a thread of its own, so a reload never costs a frame.

    Parsing a show or a set of mapping files takes a few milliseconds on an idle machine and
    tens on a busy one; done between two frames, that is a dropped frame on stage. ``submit``
    starts ``load()`` on a short-lived thread; the frame thread calls ``take()`` once a frame and
    applies what it gets (``(name, value, error)``) between two frames, which is cheap. A request
    made while a load runs waits for it and then replaces any older waiting one (the newest edit
    wins). ``wait`` blocks until nothing is loading (tests, closing).
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._idle = threading.Event()
        self._idle.set()
        self._thread: threading.Thread | None = None
        self._last: threading.Thread | None = None
        self._waiting: tuple | None = None
        self._done: list[tuple] = []

    @property
    def busy(self) -> bool:
        return not self._idle.is_set()

    def submit(self, name: str, load) -> None:
        with self._lock:
            if self._thread is not None:
                self._waiting = (name, load)
                return
            self._start(name, load)

    def _start(self, name: str, load) -> None:
        self._idle.clear()
        self._thread = self._last = threading.Thread(target=self._run, args=(name, load), name=f"reload:{name}",
                                                     daemon=True)
        self._thread.start()

    def _run(self, name: str, load) -> None:
        try:
            result: tuple[str, Any, BaseException | None] = (name, load(), None)
        except Exception as exc:  # noqa: BLE001 - a UserError is the usual case; anything else is reported too
            result = (name, None, exc)
        with self._lock:
            self._done.append(result)
            self._thread = None
            if self._waiting is not None:
                waiting, self._waiting = self._waiting, None
                self._start(*waiting)
            else:
                self._idle.set()

    def take(self) -> tuple | None:
        """The oldest finished load, or None."""
        with self._lock:
            return self._done.pop(0) if self._done else None

    def wait(self, timeout: float) -> bool:
        """Block until no load runs and its thread has ended (or ``timeout``)."""
        deadline = time.monotonic() + timeout
        if not self._idle.wait(timeout):
            return False
        last = self._last
        if last is not None:
            last.join(max(0.0, deadline - time.monotonic()))
        return last is None or not last.is_alive()
