"""The soak's watchers and scheduling on their own: the host-steal sampler, and the real-time
ranking of the render thread and the rasteriser threads above the input threads."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import threading
import time

from puppeteer import resources
from tools.soak.watch import FrameLog, StealSampler

ROOT = resources.folder("configs").parent


def test_steal_between_two_times_is_the_counter_difference_of_the_samples_around_them():
    sampler = StealSampler(16, interval=3600.0)      # one sample now; the rest set by hand
    sampler.close()
    sampler.times[:4] = [10.0, 11.0, 12.0, 13.0]
    sampler.values[:4] = [1.0, 1.5, 1.5, 4.0]
    sampler.count = 4
    assert sampler.between(11.0, 12.0) == 0.0
    assert sampler.between(11.2, 12.9) == 2.5             # from the sample before to the one after
    assert sampler.between(0.0, 99.0) == 3.0              # clipped to the samples there are
    assert sampler.between(12.5, 12.5) == 2.5


def test_the_sampler_samples_on_its_own_thread_and_is_gone_after_close():
    before = set(threading.enumerate())
    log = FrameLog(8, steal_capacity=64)
    sampler = log.steal
    assert sampler._thread in set(threading.enumerate()) - before
    assert sampler.count >= 1 and sampler.values[0] >= 0.0
    log.close()
    assert set(threading.enumerate()) - before == set()
    assert sampler._fd is None
    counted = sampler.count
    assert sampler.times[:counted].tolist() == sorted(sampler.times[:counted].tolist())


def test_the_render_thread_and_the_rasterisers_are_ranked_above_every_other_thread():
    # in a process of its own: it changes its scheduling (SCHED_RR needs root, as the soak)
    script = textwrap.dedent("""
        import os, threading
        from tools.soak.priority import rank_render_threads
        assert rank_render_threads(5) == []            # not real-time: nothing changes
        os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(5))
        ready, done = threading.Barrier(3), threading.Event()
        tids = {}
        def worker(name):
            tids[name] = threading.get_native_id()
            if name.startswith("llvmpipe"):
                with open(f"/proc/self/task/{tids[name]}/comm", "w") as f:
                    f.write(name)
            ready.wait()
            done.wait()
        threads = [threading.Thread(target=worker, args=(n,)) for n in ("llvmpipe-0", "input:box")]
        for t in threads:
            t.start()
        ready.wait()
        raised = rank_render_threads(5)
        prio = {n: os.sched_getparam(t).sched_priority for n, t in tids.items()}
        prio["render"] = os.sched_getparam(0).sched_priority
        done.set()
        for t in threads:
            t.join()
        print(sorted(raised), prio["render"], prio["llvmpipe-0"], prio["input:box"])
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["['llvmpipe-0',", "'render']", "7", "6", "5"]


SAMPLER_SCRIPT = textwrap.dedent("""
    import json, os, threading, time
    from tools.soak.watch import StealSampler
    fds = len(os.listdir("/proc/self/fd"))
    sampler = StealSampler(400, interval=0.01)
    idle = threading.Event()
    sleeper = threading.Thread(target=idle.wait, name="sleeper")
    sleeper.start()
    time.sleep(0.05)

    def spin(until):
        # 0.3 s of this thread's own CPU time, however long the shared host makes that take
        # (a wall-clock 0.3 s gave the spinner only 0.1 s of CPU when other jobs ran)
        while time.thread_time() < 0.3 and time.monotonic() < until:
            sum(range(500))

    start = time.monotonic()
    spinner = threading.Thread(target=spin, args=(start + 3.0,), name="spinner")
    spinner.start()
    spinner.join()
    end = time.monotonic()
    time.sleep(0.05)           # a sample after the end, and the spinner gone: its ticks still count
    idle.set()
    sleeper.join()
    sampler.close()
    busy = dict(sampler.threads_between(start, end, top=5))
    print(json.dumps({"busy": busy, "fds_left": len(os.listdir("/proc/self/fd")) - fds}))
""")


def test_the_sampler_tells_which_thread_ran_while_a_frame_was_slow():
    # a slow frame with no steal in it: the report names the thread that had the CPU then. In a
    # process of its own, so that no thread an earlier test (or pytest-xdist) left running in
    # this one can outrun the spinner
    import json
    done = subprocess.run([sys.executable, "-c", SAMPLER_SCRIPT], capture_output=True, text=True, timeout=60,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    busy = report["busy"]
    assert max(busy, key=busy.get) == "spinner" and busy["spinner"] >= 0.15, busy
    assert "sleeper" not in busy
    assert report["fds_left"] == 0                        # every thread's stat file closed


def test_a_thread_seen_before_python_knows_its_id_is_counted_under_its_python_name(monkeypatch):
    # a new Python thread is in /proc/self/task before threading has its native_id: the first
    # sample sees only the OS's name ("python"); the CPU it uses later goes to its own name
    from tools.soak import watch
    ticks = watch.ThreadTicks(4)
    go, spun, leave = threading.Event(), threading.Event(), threading.Event()

    def spin():
        go.wait()
        while time.thread_time() < 0.25:
            sum(range(500))
        spun.set()
        leave.wait()

    thread = threading.Thread(target=spin, name="late-named")
    thread.start()
    real = threading.enumerate
    monkeypatch.setattr(watch.threading, "enumerate", lambda: [t for t in real() if t is not thread])
    ticks.sample(0)
    monkeypatch.setattr(watch.threading, "enumerate", real)
    go.set()
    assert spun.wait(30.0)
    ticks.sample(1)
    leave.set()
    thread.join()
    ticks.close()
    busy = dict(ticks.between(0, 1, top=5))
    assert busy.get("late-named", 0.0) >= 0.15, busy

