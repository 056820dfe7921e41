"""Append records to a take file without ever stalling a frame or losing the show to the disk.

The frame loop only puts records on a queue (``put``); a writer thread encodes them and hands
them to the OS with unbuffered ``write`` calls as soon as they come, so a process killed with
SIGKILL leaves everything up to its last few frames in the file (the kernel keeps what was
written; ``fsync`` once a second guards against a power cut too). Short writes are finished on
the next try, so a line is never torn except by the kill itself, and a reader drops that one.

When writing fails (disk full, quota, a file-size limit, permission lost, read-only remount) the
writer says so in one line (``message``, and ``on_message`` once per new problem), keeps what
it could not write in memory and retries every ``retry_interval`` seconds. Should the backlog
outgrow ``max_backlog`` bytes, newer records are counted instead of kept, and a ``gap`` record
tells the reader exactly how many frames and events are missing and why. Nothing raises into
the frame loop.
"""

from __future__ import annotations

import errno
import logging
import os
import threading
import time
from collections import deque
from pathlib import Path
from typing import Callable

from puppeteer.takes import format as fmt

log = logging.getLogger(__name__)

REASONS = {errno.ENOSPC: "disk full", errno.EDQUOT: "disk quota exceeded", errno.EFBIG: "file size limit reached",
           errno.EACCES: "permission denied", errno.EPERM: "not permitted", errno.EROFS: "read-only file system",
           errno.EIO: "input/output error"}


def reason(exc: OSError) -> str:
    """A short phrase for an OS error (``disk full``), falling back to its own text."""
    found = REASONS.get(exc.errno) if exc.errno is not None else None
    return found or exc.strerror or str(exc)


def open_take_file(path: Path, overwrite: bool = False):
    """An unbuffered binary file for a new take; refuses to replace an existing one unless asked."""
    return open(path, "wb" if overwrite else "xb", buffering=0)


class TakeWriter:
    """Writes ``header`` then every ``put`` record to ``path`` on a thread of its own.

    Args:
        path: the take file (created; an existing file is an error unless ``overwrite``).
        header: the header record (``format.header``).
        opener: ``opener(path) -> file`` with ``write(bytes) -> int`` (tests pass a fake disk).
        max_backlog: bytes kept in memory while the disk refuses them before records are dropped.
        on_message: called with each new one-line problem or recovery (the overlay shows it).

    Raises OSError when the file cannot be created at all (the recorder reports it in one line).
    """

    retry_interval = 1.0
    fsync_interval = 1.0
    mark_interval = 1.0
    max_queue = 100_000          # records waiting for the thread (a disk that hangs in write)

    def __init__(self, path: Path | str, header: dict, opener: Callable | None = None, overwrite: bool = False,
                 max_backlog: int = 8 << 20, on_message: Callable[[str], None] | None = None) -> None:
        self.path = Path(path)
        self._file = (opener or (lambda p: open_take_file(p, overwrite)))(self.path)
        self.max_backlog = max_backlog
        self.on_message = on_message
        self.message = ""            # the current problem in one line ("" when all is well)
        self.problems = 0            # failed write attempts and records that could not be encoded
        self.frames = self.events = 0           # records accepted by put
        self.gap_frames = self.gap_events = 0   # dropped in all (see gap records)
        self.durable_time = None     # take time of the last frame handed to the OS
        self.bytes_written = 0
        self.reason = ""             # the last write failure in a few words ("disk full")
        self._queue: deque[dict] = deque()
        self._pending = bytearray()
        self._pending_time = None    # take time of the last frame encoded into _pending
        self._gap: list = [0, 0, ""]       # frames, events, reason dropped since the last gap record
        self._overflow = [0, 0]      # frames, events put while the queue was full
        self._next_mark = self.mark_interval
        self._last_fsync = time.monotonic()
        self._retry_at = 0.0
        self._closing = False
        self._closed = threading.Event()
        self._cv = threading.Condition()
        self._pending.extend(fmt.encode(header))
        self._thread = threading.Thread(target=self._run, name=f"take-writer:{self.path.name}", daemon=True)
        self._thread.start()

    # -- the frame loop's side ---------------------------------------------------------------
    def put(self, record: dict) -> None:
        """Queue one record (never blocks, never raises)."""
        with self._cv:
            if self._closing:
                return
            if len(self._queue) >= self.max_queue:   # the thread is stuck in a write: count, keep nothing
                self._overflow[0 if record.get("type") == "frame" else 1] += record.get("type") in ("frame", "event")
                return
            self._queue.append(record)
            self._cv.notify()

    def put_many(self, records: list[dict]) -> None:
        """Queue a frame's records at once: one lock and one wake-up of the writer thread for
        the lot (a frame of a busy show carries a hundred events), otherwise as ``put``."""
        with self._cv:
            if self._closing or not records:
                return
            room = self.max_queue - len(self._queue)
            if room >= len(records):
                self._queue.extend(records)
            else:
                self._queue.extend(records[:max(0, room)])
                for record in records[max(0, room):]:   # the thread is stuck in a write: count, keep nothing
                    self._overflow[0 if record.get("type") == "frame" else 1] += record.get("type") in ("frame", "event")
            self._cv.notify()

    def close(self, timeout: float = 2.0) -> bool:
        """Write an ``end`` record, flush, fsync and close; True when everything reached the file."""
        with self._cv:
            self._closing = True
            self._cv.notify()
        self._thread.join(timeout)
        return not self._pending and not self._thread.is_alive()

    @property
    def queued(self) -> int:
        """Records put but not yet taken by the writer thread."""
        with self._cv:
            return len(self._queue)

    @property
    def backlog(self) -> int:
        """Bytes waiting in memory for the disk."""
        return len(self._pending)

    def wait_until(self, predicate: Callable[[], bool], timeout: float) -> bool:
        """Block until ``predicate()`` holds (checked after every write attempt) or ``timeout``."""
        with self._cv:
            return self._cv.wait_for(predicate, timeout)

    def retry_now(self) -> None:
        """Try a failed write again at once instead of at the next retry interval."""
        with self._cv:
            self._retry_at = 0.0
            self._cv.notify()

    # -- the writer thread -------------------------------------------------------------------
    def _run(self) -> None:
        while True:
            with self._cv:
                while not (self._queue or self._closing or (self._pending and self._due())):
                    self._cv.wait(self._wait_time())
                batch, self._queue = self._queue, deque()
                closing = self._closing
                overflow, self._overflow = self._overflow, [0, 0]
            for record in batch:
                try:
                    self._encode(record)
                except Exception:  # a record that cannot be encoded: lose it, never the take
                    log.exception("take %s: record not encoded", self.path.name)
                    self.problems += 1
            if overflow[0] or overflow[1]:   # newer than the batch: they go missing after it
                self.frames += overflow[0]
                self.events += overflow[1]
                self._gap[0] += overflow[0]
                self._gap[1] += overflow[1]
                self._gap[2] = self._gap[2] or "the disk did not take writes"
            if closing:
                self._encode({"type": "end", "t": self._pending_time, "frames": self.frames, "events": self.events,
                              "gap_frames": self.gap_frames + self._gap[0],
                              "gap_events": self.gap_events + self._gap[1]}, force=True)
                self._write()
                self._finish()
                return
            if self._pending and self._due():
                self._write()
            self._maybe_fsync()
            with self._cv:
                self._cv.notify_all()

    def _due(self) -> bool:
        return not self.message or time.monotonic() >= self._retry_at

    def _wait_time(self) -> float:
        if self._pending and self.message:
            return max(0.001, self._retry_at - time.monotonic())
        return self.fsync_interval

    def _encode(self, record: dict, force: bool = False) -> None:
        kind = record.get("type")
        if kind == "frame":
            self.frames += 1
        elif kind == "event":
            self.events += 1
        if not force and len(self._pending) > self.max_backlog:
            if kind in ("frame", "event"):
                if not (self._gap[0] or self._gap[1]):
                    self._gap[2] = self.message.split(": ", 1)[-1].split(";")[0] or "backlog full"
                    self._say(f"take {self.path.name}: {self._gap[2]} for too long; dropping frames until "
                              f"it clears (the gap is recorded)")
                self._gap[0 if kind == "frame" else 1] += 1
            return
        if self._gap[0] or self._gap[1]:
            self._pending.extend(fmt.encode({"type": "gap", "frames": self._gap[0], "events": self._gap[1],
                                             "reason": self._gap[2]}))
            self.gap_frames += self._gap[0]
            self.gap_events += self._gap[1]
            self._gap = [0, 0, ""]
        self._pending.extend(fmt.encode(record))
        if kind == "frame":
            self._pending_time = record["t"]
            if record["t"] >= self._next_mark:
                self._next_mark = record["t"] + self.mark_interval
                self._pending.extend(fmt.encode({"type": "mark", "t": record["t"], "frames": self.frames,
                                                 "events": self.events}))

    def _write(self) -> None:
        view = memoryview(self._pending)
        done = 0
        try:
            while done < len(view):
                n = self._file.write(view[done:])
                if not n:
                    raise OSError(errno.EIO, "the file took no bytes")
                done += n
        except OSError as exc:
            self.problems += 1
            self._retry_at = time.monotonic() + self.retry_interval
            self.reason = reason(exc)
            if not self.message.startswith(f"take {self.path.name}: {self.reason}"):
                self._say(f"take {self.path.name}: {reason(exc)}; keeping the take in memory and retrying "
                          f"every {self.retry_interval:g} s (the show goes on)")
        finally:
            self.bytes_written += done
            view.release()
            del self._pending[:done]
        if not self._pending:
            self.durable_time = self._pending_time
            if self.message:
                lost = f", {self.gap_frames + self._gap[0]} frames lost (gap recorded)" if (
                    self.gap_frames or self._gap[0]) else ", nothing lost"
                self._say("", f"take {self.path.name}: writing again{lost}")

    def _maybe_fsync(self, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._last_fsync < self.fsync_interval:
            return
        self._last_fsync = now
        try:
            os.fsync(self._file.fileno())
        except (OSError, AttributeError, ValueError):
            pass  # a fake file, a pipe, or a disk that is failing anyway (reported by _write)

    def _finish(self) -> None:
        self._maybe_fsync(force=True)
        try:
            self._file.close()
        except OSError as exc:
            self._say(f"take {self.path.name}: closing failed: {reason(exc)}")
        if self._pending:
            self._say(f"take {self.path.name}: {len(self._pending) // 1024 + 1} KB could not be written "
                      f"({self.reason or 'write failed'}); the file holds the take up to "
                      f"{self.durable_time or 0:.1f} s")
        with self._cv:
            self._closed.set()
            self._cv.notify_all()

    def _say(self, message: str, announce: str | None = None) -> None:
        changed = message != self.message
        self.message = message
        line = announce if announce is not None else message
        if (changed or announce) and line:
            log.info("%s", line)
            if self.on_message is not None:
                try:
                    self.on_message(line)
                except Exception:  # the overlay failing must not stop the writer
                    log.exception("take message callback failed")
