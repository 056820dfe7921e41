"""Run a soak: the offscreen live loop with the three fast devices, a take recording, faults.

``run_soak(options)`` builds the show (``rig.py``) in a run folder, puts the take folder on a
disk it can fill (``disk.py``), starts the live app on an offscreen EGL surface, records a take
from the first frame to the last, runs the fault schedule (``faults.py``) on a thread of its own
while the render thread does nothing but draw frames, and then closes everything and measures
what is left. The numbers come back as a ``SoakResult`` (``report.py`` turns it into text,
JSON and the table in docs/reliability.md, and judges it against the targets; ``injector.py``
runs and judges the faults).
"""

from __future__ import annotations

import gc
import logging
import os
import platform
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tools.soak import faults as fault_kinds
from tools.soak import ledger as ledgers
from tools.soak.disk import take_disk
from tools.soak.injector import FaultRecord, during, judge, run_faults
from tools.soak.pauses import PauseWatcher
from tools.soak.priority import rank_render_threads
from tools.soak.rig import devices as soak_devices
from tools.soak.rig import write_show
from tools.soak.watch import FrameLog, GcPauses, MessageLog, open_fds, rss_bytes, shared_bytes, thread_cpu

log = logging.getLogger(__name__)


@dataclass
class SoakOptions:
    duration: float = 600.0
    warmup: float = 5.0                 # seconds left out of the frame-time and memory targets
    size: tuple[int, int] = (640, 360)
    msaa: int = 0
    fps: float = 45.0
    disk: str = "auto"                  # auto, tmpfs, hook
    faults: bool = True
    only: tuple[str, ...] = ()          # run only the faults of these names (faults.fault_names)
    seed: int = 7
    folder: Path | None = None
    namespaced: bool = False            # the process has a private mount namespace (tmpfs allowed)
    nice: int | None = None             # set the process's niceness (a show machine favours the show)
    realtime: int = 0                   # SCHED_RR priority for the whole process (0: normal scheduling)


@dataclass
class SoakResult:
    options: SoakOptions
    wall: float = 0.0
    frames: int = 0
    frame_ms: np.ndarray = field(default_factory=lambda: np.zeros(0))      # after warm-up
    worst: list[tuple[float, float, str, dict[str, float]]] = field(default_factory=list)     # (ms, at s, during, phase ms)
    rss_start: int = 0
    rss_end: int = 0
    shared_start: int = 0                                   # of which file-backed or shared (statm)
    shared_end: int = 0
    ledgers: list = field(default_factory=list)
    faults: list[FaultRecord] = field(default_factory=list)
    faults_planned: int = 0
    take: dict = field(default_factory=dict)
    close_s: float = 0.0
    close_parts: tuple[float, float] = (0.0, 0.0)     # closing the devices, then the rest of the app
    threads_left: list[str] = field(default_factory=list)
    fds_before: int = 0
    fds_after: int = 0
    disk_kind: str = ""
    load: tuple[float, float, float] = (0.0, 0.0, 0.0)
    cpu_s: float = 0.0
    machine: str = ""
    gc_ms: tuple[int, float, float] = (0, 0.0, 0.0)        # collections, total and longest pause
    nice: int = 0
    scheduling: str = "normal"
    phases_ms: dict = field(default_factory=dict)          # median time of each phase of a frame
    threads_cpu: dict = field(default_factory=dict)        # CPU seconds by thread name
    rss_curve: list = field(default_factory=list)          # (seconds, RSS bytes) every 10 s
    steal_s: float = 0.0                                    # CPU the host stole after the warm-up (all CPUs)
    worst_steal: list = field(default_factory=list)        # per worst frame: (s stolen in it, in the second around it)
    worst_threads: list = field(default_factory=list)      # per worst frame: [(thread, CPU s)] busiest in it
    over_50: list = field(default_factory=list)            # every frame over 50 ms: (ms, s stolen in it, at s, s paused in it)
    pauses: list = field(default_factory=list)             # the machine's pauses after the warm-up: (at s, ms)
    pause_watcher: str = ""                                 # how the pause watcher ran
    worst_paused: list = field(default_factory=list)       # per worst frame: s the machine was paused in it
    t0_monotonic: float = 0.0                               # time.monotonic() at the start (to match a profiler's clock)


class SoakContext:
    """What the faults act on and observe, shared between the fault thread and the checks."""

    def __init__(self, app, disk, folder: Path, messages: MessageLog) -> None:
        self.app, self.disk, self.folder, self.log = app, disk, folder, messages
        self.stopping = threading.Event()
        self._by_label = {d.spec.label: d for d in app.devices.devices}
        self._kinds = {d.label: d.kind for d in soak_devices()}
        self._baseline: dict[str, int] = {}
        self._restored_at = 0.0
        self._mapping_at_restore = None

    def source(self, label: str):
        return self._by_label[label].source

    def kind(self, label: str) -> str:
        return self._kinds[label]

    def mapping_file(self, label: str) -> Path:
        return self._by_label[label].spec.mapping

    def applied(self, label: str) -> int:
        engine = self.app.engine
        return sum(engine.by_device[d]["matched"] for d in list(self.source(label).emitted))

    def mark_restore(self) -> None:
        self._restored_at = time.monotonic()
        self._mapping_at_restore = self.app.engine.mapping
        self._baseline = {label: self.applied(label) for label in self._by_label}

    def applied_since_restore(self, label: str) -> int:
        return self.applied(label) - self._baseline.get(label, 0)

    def mapping_replaced_since_restore(self) -> bool:
        """The engine plays another mapping than at the restore (the fixed file was applied;
        the overlay's "mapping reloaded" may still be showing from before, so not that)."""
        return self.app.engine.mapping is not self._mapping_at_restore

    def recorder(self):
        control = self.app.record.recorder
        return getattr(control, "recorder", None)

    def writer(self):
        recorder = self.recorder()
        return recorder.writer if recorder is not None else None

    def take_size_now(self) -> int:
        """Bytes of the take file on disk this moment. The file is append-only, so its first
        that many bytes are what a reader would have found now (parsed after the run, where
        the parsing cannot slow the show down)."""
        recorder = self.recorder()
        if recorder is None or recorder.path is None or not recorder.path.exists():
            return 0
        return recorder.path.stat().st_size


def _check_take(ctx: SoakContext, frames_recorded: int, events_recorded: int, records: list[FaultRecord]) -> dict:
    from puppeteer.takes.reader import load_take, parse_take
    recorder = ctx.recorder()
    if recorder is None or not recorder.takes:
        return {"loaded": False, "problem": "no take was recorded"}
    path = recorder.takes[-1]
    try:
        take = load_take(path)
    except Exception as exc:  # noqa: BLE001 - the target is that it loads: say why it did not
        return {"loaded": False, "path": str(path), "problem": str(exc)}
    for rec in records:            # what the file held while its disk was full
        if rec.on_disk >= 0:
            try:
                held = parse_take(path.read_bytes()[:rec.on_disk], path)
                rec.detail = (f"the take loaded up to the fault: {len(held.times)} frames, "
                              f"{held.times[-1] if len(held.times) else 0:.1f} s")
            except Exception as exc:   # noqa: BLE001 - reported, and the fault then fails
                rec.detail = f"the take did not load while the disk was full: {exc}"
                rec.missing.append("(take not loadable during the fault)")
    gap_frames = sum(int(g.get("frames", 0)) for g in take.gaps)
    gap_events = sum(int(g.get("events", 0)) for g in take.gaps)
    return {"loaded": True, "path": str(path), "complete": bool(take.complete), "frames": len(take.times),
            "frames_drawn": frames_recorded, "events": len(take.events), "events_drained": events_recorded,
            "gap_frames": gap_frames, "gap_events": gap_events, "problems": list(take.problems),
            "bytes": path.stat().st_size if path.exists() else 0}


def run_soak(options: SoakOptions) -> SoakResult:
    from puppeteer.app.live import LiveApp, freeze_startup_objects
    from puppeteer.app.messages import Messages
    from puppeteer.app.show import load_show
    from puppeteer.pipeline.surface import OffscreenSurface
    from puppeteer.takes.live import LiveRecorder

    if options.nice is not None:
        os.nice(options.nice - os.nice(0))
    if options.realtime:            # before any thread starts: threads inherit the policy
        try:
            os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(options.realtime))
        except OSError as exc:       # not root: the soak runs, and the report says how
            log.warning("no real-time scheduling (%s); running with normal priority", exc)
    policy = "SCHED_RR " + str(os.sched_getparam(0).sched_priority) if os.sched_getscheduler(0) == os.SCHED_RR else "normal"
    result = SoakResult(options, nice=os.nice(0), scheduling=policy, machine=f"{os.cpu_count()} cores, {platform.machine()}, Python "
                                         f"{platform.python_version()}")
    own_tmp = tempfile.TemporaryDirectory(prefix="puppeteer-soak-") if options.folder is None else None
    folder = Path(own_tmp.name) if own_tmp else Path(str(options.folder))
    disk = take_disk(folder / "takes", options.disk, options.namespaced)
    result.disk_kind = disk.kind
    def recorder(*parts):
        return LiveRecorder(*parts, **disk.recorder_options())
    surface = None
    try:
        show = load_show(write_show(folder / "show", disk.folder, options.size, options.msaa, options.fps,
                                    options.seed))
        surface = OffscreenSurface(show.size)
        threads_before = set(threading.enumerate())
        result.fds_before = open_fds()
        messages = Messages()
        app = LiveApp(show, surface, messages=messages, recorder=recorder)
        capacity = int((options.duration + 60) * options.fps * 1.5) + 1000
        frames, shown = FrameLog(capacity, steal_capacity=int((options.duration + 60) * 20)), MessageLog(messages)
        app.loop.hooks += [frames, shown]
        app.watcher.interval = 0.1
        missing = app.devices.wait_connected(10.0)
        if missing:
            raise RuntimeError(f"devices did not connect: {', '.join(missing)}")
        ctx = SoakContext(app, disk, folder, shown)
        pauses = PauseWatcher(options.realtime + 3 if 0 < options.realtime <= 96 else 0)
        result.pause_watcher = ("not running" if not pauses.running else
                                f"SCHED_RR {options.realtime + 3}" if pauses.ranked else "normal priority")
        freeze_startup_objects()        # what app.run does before the first frame
        gc_pauses = GcPauses()
        gc.callbacks.append(gc_pauses)
        cpu0 = time.process_time()
        t0 = time.monotonic()
        t_end = t0 + options.duration
        if not app.record.start():
            said = messages.get("record")
            raise RuntimeError("the take did not start: " + (said.text if said else ""))
        drained0, frames0 = app.queue.drained, frames.count
        plan = (fault_kinds.schedule(options.duration, options.warmup, tail=6.0, only=options.only)
                if options.faults else [])
        result.faults_planned = len(plan)
        thread = threading.Thread(target=run_faults, args=(ctx, plan, t0, t_end, result.faults),
                                  name="soak-faults", daemon=True)
        thread.start()
        if 0 < options.realtime <= 97:   # after every thread it starts itself: they keep the base
            raised = rank_render_threads(options.realtime)
            if raised:
                result.scheduling += (f" (the render thread at {options.realtime + 2}, "
                                      f"{len(raised) - 1} rasteriser threads at {options.realtime + 1})")
        warm_end = t0 + options.warmup
        while time.monotonic() < warm_end:
            app.loop.step()
        result.rss_start, result.shared_start = rss_bytes(), shared_bytes()
        next_sample = time.monotonic()
        while time.monotonic() < t_end:
            app.loop.step()
            if time.monotonic() >= next_sample:        # the memory curve, every 10 s
                result.rss_curve.append((time.monotonic() - t0, rss_bytes()))
                next_sample += 10.0
        writer = ctx.writer()
        if writer is not None:         # the take writer's queue is transient: let it drain first
            writer.wait_until(lambda: writer.queued == 0, 2.0)
        result.rss_end, result.shared_end = rss_bytes(), shared_bytes()
        pauses.stop()
        result.threads_cpu = thread_cpu()
        gc.callbacks.remove(gc_pauses)
        if os.sched_getscheduler(0) == os.SCHED_RR:    # the show is over: the checks run as any job
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
        ctx.stopping.set()
        thread.join(5.0)
        frames_recorded = frames.count - frames0
        events_recorded = app.queue.drained - drained0
        app.record.stop()
        result.wall = time.monotonic() - t0
        result.cpu_s = time.process_time() - cpu0
        result.load = os.getloadavg()
        # close: devices first (their counters are final once their threads end), then the rest
        closing = time.monotonic()
        app.devices.close()
        make = {"midi": ledgers.midi_ledger, "serial": ledgers.serial_ledger, "hid": ledgers.hid_ledger}
        for dev in soak_devices(options.seed):
            result.ledgers.append(make[dev.kind](dev.label, ctx.source(dev.label), app.queue, app.engine))
        devices_closed = time.monotonic()
        app.close()
        result.close_parts = (devices_closed - closing, time.monotonic() - devices_closed)
        deadline = closing + 1.0
        while time.monotonic() < deadline and set(threading.enumerate()) - threads_before:
            time.sleep(0.01)
        result.close_s = time.monotonic() - closing
        result.threads_left = sorted(t.name for t in set(threading.enumerate()) - threads_before)
        result.fds_after = open_fds()
        swaps = frames.times()
        result.frames = len(swaps)
        keep = swaps[1:] >= warm_end
        intervals = np.diff(swaps)[keep] * 1000.0
        result.frame_ms = intervals
        judge(result.faults, shown, swaps, t0)
        order = np.argsort(intervals)[::-1][:5]
        at = swaps[1:][keep]
        index = np.flatnonzero(keep) + 1          # frame numbers of the intervals
        phases = {k: r.values() for k, r in app.stats.phases.items()}
        result.phases_ms = {k: float(np.median(v) * 1000.0) for k, v in phases.items() if len(v)}
        result.worst = [(float(intervals[i]), float(at[i] - t0), during(result.faults, at[i] - t0),
                         {k: float(v[index[i]] * 1000.0) for k, v in phases.items() if index[i] < len(v)})
                        for i in order]
        result.steal_s = frames.steal_between(warm_end, swaps[-1] if len(swaps) else warm_end)
        result.worst_steal = [(frames.steal_between(at[i] - intervals[i] / 1000.0, at[i]),
                               frames.steal_between(at[i] - 0.5, at[i] + 0.5)) for i in order]
        result.worst_threads = [frames.threads_between(at[i] - intervals[i] / 1000.0, at[i]) for i in order]
        result.worst_paused = [pauses.between(at[i] - intervals[i] / 1000.0, at[i]) for i in order]
        result.over_50 = [(float(intervals[i]), frames.steal_between(at[i] - intervals[i] / 1000.0, at[i]),
                           float(at[i] - t0), pauses.between(at[i] - intervals[i] / 1000.0, at[i]))
                          for i in np.flatnonzero(intervals > 50.0)]
        result.pauses = [(a - t0, (b - a) * 1000.0) for a, b in pauses.pauses if a >= warm_end]
        result.t0_monotonic = t0
        result.take = _check_take(ctx, frames_recorded, events_recorded, result.faults)
        result.gc_ms = gc_pauses.summary()
        return result
    finally:
        gc.callbacks[:] = [c for c in gc.callbacks if not isinstance(c, GcPauses)]
        if surface is not None:
            surface.close()
        disk.close()
        if own_tmp is not None:
            own_tmp.cleanup()

