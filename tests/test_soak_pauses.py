"""The soak's pause watcher: a process of its own that notes each wake-up it was kept from."""

import os
import signal
import time

from tools.soak.pauses import PauseWatcher
from tools.soak.report import host_caused


def test_a_stopped_watcher_reports_the_time_it_was_kept_from_running():
    watcher = PauseWatcher()
    assert watcher.running
    time.sleep(0.1)
    pid = watcher._proc.pid
    os.kill(pid, signal.SIGSTOP)           # as the host stopping the machine: it cannot run
    start = time.monotonic()
    time.sleep(0.15)
    os.kill(pid, signal.SIGCONT)
    end = time.monotonic()
    time.sleep(0.05)
    pauses = watcher.stop()
    assert not watcher.running
    long = [(a, b) for a, b in pauses if b - a > 0.1]
    assert len(long) == 1, pauses
    a, b = long[0]
    assert start - 0.01 <= a <= start + 0.01 and end - 0.01 <= b <= end + 0.05
    assert abs(watcher.between(start, end) - (min(b, end) - max(a, start))) < 1e-9
    assert watcher.between(end + 1.0, end + 2.0) == 0.0


def test_pause_overlap_adds_the_parts_inside_the_window():
    watcher = PauseWatcher.__new__(PauseWatcher)
    watcher.pauses = [(1.0, 1.02), (2.0, 2.05), (3.0, 3.01)]
    watcher._proc = None
    assert abs(watcher.between(1.99, 3.005) - 0.055) < 1e-12
    assert abs(watcher.between(2.04, 2.06) - 0.01) < 1e-12
    assert watcher.between(1.5, 1.9) == 0.0


def test_frames_the_host_caused_are_those_with_steal_or_a_pause_in_them():
    assert host_caused((60.0, 0.02, 10.0, 0.0))       # two ticks of steal
    assert host_caused((60.0, 0.0, 10.0, 0.012))      # the machine paused 12 ms
    assert not host_caused((60.0, 0.01, 10.0, 0.004))
    assert not host_caused((60.0, 0.0, 10.0))         # an older report without pauses
