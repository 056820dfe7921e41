"""What a soak watches while the show runs: the swap time of every frame and what the overlay said.

Both are frame hooks of the live loop, so they see exactly the frames that were drawn and the
messages the overlay drew in them. Storage is allocated up front (a frame log sized for the
run, a capped message list), so watching does not grow the memory the soak measures.
"""

from __future__ import annotations

import os
import threading
import time

import numpy as np


class FrameLog:
    """Swap times of every frame (``time.monotonic``), in a preallocated array; with the host's
    steal sampled beside it (``StealSampler``), so that a slow frame can be told from a frame
    the hypervisor took the machine away from."""

    def __init__(self, capacity: int, steal_capacity: int = 0) -> None:
        self.swaps = np.full(capacity, 0.0, dtype=np.float64)     # committed now, not as it fills
        self.count = 0
        self.overflow = 0
        self.steal = StealSampler(steal_capacity) if steal_capacity else None

    def on_frame(self, frame) -> None:
        swap = frame.swap_time if frame.swap_time is not None else time.monotonic()
        if self.count < len(self.swaps):
            self.swaps[self.count] = swap
            self.count += 1
        else:
            self.overflow += 1

    def times(self) -> np.ndarray:
        return self.swaps[: self.count]

    def steal_between(self, start: float, end: float) -> float:
        return self.steal.between(start, end) if self.steal is not None else 0.0

    def threads_between(self, start: float, end: float) -> list[tuple[str, float]]:
        """The busiest threads of this process from ``start`` to ``end`` (StealSampler's)."""
        return self.steal.threads_between(start, end) if self.steal is not None else []

    def close(self) -> None:
        if self.steal is not None:
            self.steal.close()


class StealSampler:
    """The ``steal`` column of /proc/stat (all CPUs: time a virtual machine's CPUs had work but
    the host ran something else), sampled every ``interval`` s on a thread of its own into a
    preallocated array. Not read by the render thread: a read is a system call, and every
    system call of the render thread lets an input thread take the interpreter lock, which
    cost the frame about half a millisecond each time (measured in the soak). A clock tick
    (10 ms) is the counter's resolution; all zeros where there is no /proc/stat."""

    def __init__(self, capacity: int, interval: float = 0.05) -> None:
        self.times = np.full(capacity, np.inf, dtype=np.float64)
        self.values = np.full(capacity, 0.0, dtype=np.float64)
        self.count = 0
        self.interval = interval
        self._tick = os.sysconf("SC_CLK_TCK")
        try:
            self._fd: int | None = os.open("/proc/stat", os.O_RDONLY)
        except OSError:
            self._fd = None
        self.threads = ThreadTicks(capacity)
        self._stop = threading.Event()
        self._sample()
        self._thread = threading.Thread(target=self._run, name="soak-steal", daemon=True)
        self._thread.start()

    def _read(self) -> float:
        if self._fd is None:
            return 0.0
        try:
            fields = os.pread(self._fd, 256, 0).split(b"\n", 1)[0].split()
            return int(fields[8]) / self._tick if len(fields) > 8 else 0.0
        except (OSError, ValueError):
            return 0.0

    def _sample(self) -> None:
        if self.count < len(self.times):
            self.values[self.count] = self._read()
            self.threads.sample(self.count)
            self.times[self.count] = time.monotonic()
            self.count += 1

    def _run(self) -> None:
        while not self._stop.wait(self.interval):
            self._sample()

    def between(self, start: float, end: float) -> float:
        """Seconds stolen (all CPUs) from the last sample at or before ``start`` to the first at
        or after ``end``."""
        n = self.count
        if n < 2:
            return 0.0
        times = self.times[:n]
        a = max(0, int(np.searchsorted(times, start, side="right")) - 1)
        b = min(n - 1, int(np.searchsorted(times, end, side="left")))
        return float(self.values[b] - self.values[a])

    def threads_between(self, start: float, end: float, top: int = 3) -> list[tuple[str, float]]:
        """The ``top`` threads by CPU seconds from the sample at or before ``start`` to the first
        at or after ``end`` (what ran while a frame was slow), busiest first."""
        n = self.count
        if n < 2:
            return []
        times = self.times[:n]
        a = max(0, int(np.searchsorted(times, start, side="right")) - 1)
        b = min(n - 1, int(np.searchsorted(times, end, side="left")))
        return self.threads.between(a, b, top)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(1.0)
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
        self.threads.close()


class ThreadTicks:
    """CPU clock ticks (user + system) of each of this process's threads at every steal sample,
    so a slow frame can be matched with the thread that ran instead of the render thread (a
    stall with no steal in it is another thread holding the interpreter lock or the core).

    Preallocated (``capacity`` samples x ``MAX_THREADS`` columns, committed at the start, so the
    soak's memory target is not moved) and read with ``pread`` on each thread's ``stat`` file kept
    open, about 5 us a thread; threads beyond ``MAX_THREADS`` are not followed. A column is a
    thread name (Python's, or the OS's for llvmpipe's), threads of one name summed."""

    MAX_THREADS = 32

    def __init__(self, capacity: int) -> None:
        # filled, not np.zeros: calloc's pages are committed only as the rows are written, and
        # 1.7 MB of a ten-minute run's table would show up as memory growth
        self.ticks = np.full((capacity, self.MAX_THREADS), 0.0, dtype=np.float32)
        self.names: list[str] = []
        self._column: dict[str, int] = {}
        self._files: dict[int, tuple[int, int]] = {}       # tid -> (fd, column)
        self._seen: set[int] = set()
        self._last: dict[int, int] = {}                    # tid -> ticks at its last sample
        self._unnamed: dict[int, int] = {}                 # tid named by the OS -> looks left
        self._task = "/proc/self/task"

    #: samples in which a thread the OS names (``python``, ``llvmpipe-0``) is looked up again by
    #: Python's name: a Python thread is in /proc before its ``native_id`` is known to threading
    RENAME_LOOKS = 5

    def _follow(self) -> None:
        try:
            tids = [int(t) for t in os.listdir(self._task)]
        except OSError:
            return
        names = None
        if self._unnamed:
            names = {t.native_id: t.name for t in threading.enumerate()}
            self._rename(names)
        for tid in tids:
            if tid in self._seen:
                continue
            self._seen.add(tid)
            if names is None:
                names = {t.native_id: t.name for t in threading.enumerate()}
            try:
                with open(f"{self._task}/{tid}/comm") as f:
                    name = names.get(tid) or f.read().strip()
                fd = os.open(f"{self._task}/{tid}/stat", os.O_RDONLY)
            except OSError:
                continue
            column = self._column_of(name)
            if column is None:
                os.close(fd)
                continue
            if tid not in names:
                self._unnamed[tid] = self.RENAME_LOOKS
            self._files[tid] = (fd, column)

    def _column_of(self, name: str) -> int | None:
        column = self._column.get(name)
        if column is None:
            if len(self.names) >= self.MAX_THREADS:
                return None
            column = self._column[name] = len(self.names)
            self.names.append(name)
        return column

    def _rename(self, names: dict[int | None, str]) -> None:
        """Threads first seen under the OS's name that Python now names move to that name's
        column (what they used before stays where it was counted: at most a sample's worth)."""
        for tid, looks in list(self._unnamed.items()):
            name = names.get(tid)
            held = self._files.get(tid)
            if name is not None and held is not None:
                column = self._column_of(name)
                if column is not None:
                    self._files[tid] = (held[0], column)
            if name is not None or held is None or looks <= 1:
                del self._unnamed[tid]
            else:
                self._unnamed[tid] = looks - 1

    def sample(self, row: int) -> None:
        """Row ``row``: every column's ticks so far (the previous row plus what each followed
        thread used since its last sample; an ended thread's ticks stay counted)."""
        self._follow()
        out = self.ticks[row]
        if row:
            out[:] = self.ticks[row - 1]
        for tid, (fd, column) in list(self._files.items()):
            try:
                fields = os.pread(fd, 512, 0).rsplit(b")", 1)[1].split()
                ticks = int(fields[11]) + int(fields[12])
            except (OSError, ValueError, IndexError):      # the thread ended
                os.close(fd)
                del self._files[tid]
                continue
            out[column] += ticks - self._last.get(tid, 0)
            self._last[tid] = ticks

    def between(self, a: int, b: int, top: int) -> list[tuple[str, float]]:
        tick = os.sysconf("SC_CLK_TCK")
        used = (self.ticks[b, :len(self.names)] - self.ticks[a, :len(self.names)]) / tick
        order = np.argsort(used)[::-1][:top]
        return [(self.names[i], float(used[i])) for i in order if used[i] > 0]

    def close(self) -> None:
        for fd, _ in self._files.values():
            os.close(fd)
        self._files.clear()


class MessageLog:
    """Every message the overlay showed, once per (key, text), with the time it first showed."""

    def __init__(self, messages, limit: int = 20000) -> None:
        self.messages = messages
        self.limit = limit
        self.shown: list[tuple[float, str, str]] = []     # (monotonic time, level, text)
        self._current: set[tuple[str, str]] = set()

    def on_frame(self, frame) -> None:
        now = frame.swap_time or time.monotonic()
        current = set()
        for m in self.messages.lines():
            item = (m.key, m.text)
            current.add(item)
            if item not in self._current and len(self.shown) < self.limit:
                self.shown.append((now, m.level, m.text))
        self._current = current

    def between(self, start: float, end: float) -> list[str]:
        return [text for t, _, text in self.shown if start <= t <= end]

    def close(self) -> None:
        pass


def rss_bytes() -> int:
    """Resident set size of this process now."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def shared_bytes() -> int:
    """The part of the resident set that is file-backed or shared (libraries' code and data
    pages, mapped files): the rest is the process's own (anonymous) memory."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[2]) * os.sysconf("SC_PAGE_SIZE")


def open_fds() -> int:
    return len(os.listdir("/proc/self/fd"))


def thread_cpu() -> dict[str, float]:
    """CPU seconds of every thread of this process by name (Python's names where it has one,
    the OS's otherwise, e.g. llvmpipe's rasteriser threads), summed over threads of a name."""
    names = {t.native_id: t.name for t in threading.enumerate()}
    tick = os.sysconf("SC_CLK_TCK")
    out: dict[str, float] = {}
    for tid in os.listdir("/proc/self/task"):
        try:
            with open(f"/proc/self/task/{tid}/stat") as f:
                stat = f.read()
            with open(f"/proc/self/task/{tid}/comm") as f:
                comm = f.read().strip()
        except OSError:          # the thread ended meanwhile
            continue
        fields = stat.rsplit(")", 1)[1].split()
        seconds = (int(fields[11]) + int(fields[12])) / tick
        name = names.get(int(tid), comm)
        out[name] = out.get(name, 0.0) + seconds
    return out


class GcPauses:
    """Times the garbage collector's pauses (they stop every Python thread, the render one too)."""

    def __init__(self) -> None:
        self.count, self.total, self.longest = 0, 0.0, 0.0
        self._start = 0.0

    def __call__(self, phase: str, info: dict) -> None:
        if phase == "start":
            self._start = time.perf_counter()
        else:
            pause = time.perf_counter() - self._start
            self.count += 1
            self.total += pause
            self.longest = max(self.longest, pause)

    def summary(self) -> tuple[int, float, float]:
        return self.count, self.total * 1000.0, self.longest * 1000.0
