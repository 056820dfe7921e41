"""Real-time priorities of the show's threads: the render thread and its rasteriser first.

With ``--realtime PRIO`` the soak runs under ``SCHED_RR`` at PRIO, and every thread inherits
it: the render thread, llvmpipe's rasteriser threads (Mesa names them ``llvmpipe-N``), the input
adapters, the simulated devices and the take writer. Under round robin a woken thread of equal
priority waits until the running one blocks or spends its 100 ms quantum, so on two cores the
render thread or a rasteriser could wait behind an input thread for a core (up to 9 ms in a
solve, measured). ``rank_render_threads`` puts the render thread (the caller) two steps above
the rest and the rasteriser threads one, so the render thread always has a core when it can
run (its work never waits behind a rasteriser: while it draws, the rasterisers go on on the
other core, and while it waits in the present they have both), and the rasterisers come before
the input threads. Those lose nothing but a few milliseconds of latency while a frame is
rasterised (their devices buffer far more: a pty holds 0.4 s of the serial box, the MIDI and
HID queues more). Threads that the render thread starts later (a mapping reload) inherit its
priority.
"""

from __future__ import annotations

import logging
import os
import threading

log = logging.getLogger(__name__)

RASTERISER_PREFIX = "llvmpipe-"


def thread_names() -> dict[int, str]:
    """The OS name (``comm``) of every thread of this process, by native thread id."""
    out: dict[int, str] = {}
    for tid in os.listdir("/proc/self/task"):
        try:
            with open(f"/proc/self/task/{tid}/comm") as f:
                out[int(tid)] = f.read().strip()
        except OSError:        # the thread ended meanwhile
            continue
    return out


def rank_render_threads(base: int) -> list[str]:
    """Set the calling thread to SCHED_RR at ``base + 2`` and the rasteriser threads at
    ``base + 1``; the names of the threads raised (none when this process is not under SCHED_RR)."""
    if os.sched_getscheduler(0) != os.SCHED_RR:
        return []
    me = threading.get_native_id()
    raised = []
    for tid, name in thread_names().items():
        if tid == me or name.startswith(RASTERISER_PREFIX):
            try:
                os.sched_setscheduler(tid, os.SCHED_RR, os.sched_param(base + (2 if tid == me else 1)))
                raised.append("render" if tid == me else name)
            except OSError as exc:      # the thread ended, or no permission: the run goes on
                log.warning("could not raise thread %s (%s): %s", tid, name, exc)
    return raised
