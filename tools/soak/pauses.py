"""Times the whole machine did not run: a watcher process that should wake every 2 ms, and didn't.

This virtual machine's host pauses it, both CPUs at once, for 10-40 ms about every 120 s (seen
with ``perf record -a``: both CPUs stop taking samples in the same milliseconds, the idle task
included), and such a pause is often not in /proc/stat's ``steal``, which counts only the time
a CPU was ready to run and waiting for the host. A frame that falls into one is late whatever
the show does. To tell those frames apart, the soak starts this watcher: a small process of its
own (so it never takes the show's interpreter lock) at a real-time priority above every thread
of the show, that sleeps 2 ms at a time and writes down each wake-up more than ``LATE`` late.
Nothing in the virtual machine can keep a thread of the top priority from running for that
long but the host (or the kernel itself), so those are the machine's pauses.

It costs a few microseconds 500 times a second. Without real-time scheduling (not root) it runs
at normal priority; its lateness then also counts the show's own threads, and the report says
that it was not ranked.
"""

from __future__ import annotations

import bisect
import json
import subprocess
import sys

LATE = 0.005          # seconds a wake-up must be late to count as a pause

_WATCHER = r"""
import json, os, select, sys, time
ranked = False
if len(sys.argv) > 1 and int(sys.argv[1]) > 0:
    try:
        os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(int(sys.argv[1])))
        ranked = True
    except OSError:
        pass
period, late, limit = 0.002, float(sys.argv[2]), 100000
pauses = []
stdin = sys.stdin.fileno()
print(json.dumps({"ranked": ranked}), flush=True)
expected = time.monotonic() + period
while True:
    ready, _, _ = select.select([stdin], [], [], max(0.0, expected - time.monotonic()))
    now = time.monotonic()
    if ready:
        break
    if now - expected > late and len(pauses) < limit:
        pauses.append((expected, now))
    expected = now + period
print(json.dumps({"pauses": pauses}), flush=True)
"""


class PauseWatcher:
    """The watcher process; ``stop()`` collects its pauses as (start, end) monotonic times.

    ``priority``: the SCHED_RR priority to ask for (above the show's render thread), 0 for none.
    """

    def __init__(self, priority: int = 0, late: float = LATE) -> None:
        self.pauses: list[tuple[float, float]] = []
        self.ranked = False
        self._proc: subprocess.Popen | None = None
        try:
            self._proc = subprocess.Popen([sys.executable, "-c", _WATCHER, str(priority), str(late)],
                                          stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
            assert self._proc.stdout is not None        # stdout=PIPE
            self.ranked = bool(json.loads(self._proc.stdout.readline() or "{}").get("ranked"))
        except (OSError, ValueError):      # no watcher: the report shows no pauses and says so
            self._proc = None

    @property
    def running(self) -> bool:
        return self._proc is not None

    def stop(self) -> list[tuple[float, float]]:
        if self._proc is None:
            return self.pauses
        try:
            out, _ = self._proc.communicate("", timeout=5.0)
            for line in out.splitlines():
                data = json.loads(line)
                if "pauses" in data:
                    self.pauses = [(float(a), float(b)) for a, b in data["pauses"]]
        except (subprocess.TimeoutExpired, ValueError, OSError):
            self._proc.kill()
            self._proc.wait()
        self._proc = None
        self._starts = [a for a, _ in self.pauses]
        return self.pauses

    def between(self, start: float, end: float) -> float:
        """Seconds of pause that overlap [start, end]."""
        starts = getattr(self, "_starts", None) or [a for a, _ in self.pauses]
        i = max(0, bisect.bisect_right(starts, start) - 1)
        total = 0.0
        for a, b in self.pauses[i:]:
            if a > end:
                break
            total += max(0.0, min(b, end) - max(a, start))
        return total
