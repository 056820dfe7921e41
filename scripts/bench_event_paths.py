"""Per-event cost of the input paths, for A/B runs against another checkout (prints medians).

    PYTHONPATH=. python3 scripts/bench_event_paths.py [--seconds 4] [--reps 5]
    cd /work/base && PYTHONPATH=/work/base python3 /work/wt-XXX/scripts/bench_event_paths.py

Measured on the soak's three simulated devices (``tools/soak/rig.py``: MIDI at 1,000 messages/s,
the serial box at 500 frames/s, the DualShock 4 recording at 250 reports/s), all through their
real adapters:
  1. CPU per second of each device thread while the main thread only drains the queue;
  2. the MappingEngine on the event stream those devices produced (captured first; ``--save``
     keeps it and ``--load`` replays it, so two checkouts run the same stream), with the soak's
     mappings: CPU per event, and a hash of the face state after every step (equal hashes on
     the same stream: the same behaviour);
  3. PadModel.feed over the DS4 recording: CPU per report, and a hash of the events;
  4. recording a take of the same stream: CPU per event in the frame hook and in the writer.
CPU is thread time (this machine is shared; wall time is noisier). A benchmark, not a test.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path.cwd()


def _rig():
    try:
        from tools.soak import rig
    except ImportError:          # an older checkout kept the soak in the package
        from puppeteer.soak import rig  # type: ignore[no-redef]
    return rig


def _fields(ev) -> tuple:
    return (ev.device, ev.control, ev.raw, ev.value, ev.timestamp, ev.kind, ev.relative, ev.velocity)


def _thread_cpu() -> dict[int, float]:
    out = {}
    for tid in os.listdir("/proc/self/task"):
        try:
            fields = Path(f"/proc/self/task/{tid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        out[int(tid)] = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    return out


def device_threads(seconds: float) -> list[list]:
    """Run the soak's devices; print each thread's CPU ms/s; return the drained frames."""
    from puppeteer.inputs.events import EventQueue
    from puppeteer.inputs.open import open_source
    queue = EventQueue()
    sources = [open_source(d.url, queue).start() for d in _rig().devices()]
    time.sleep(1.5)                      # connected and warm
    queue.drain()
    names = {t.native_id: t.name for t in threading.enumerate()}
    before, start, frames = _thread_cpu(), time.monotonic(), []
    while time.monotonic() - start < seconds:
        time.sleep(1 / 45)
        frames.append(queue.drain())
    after, elapsed = _thread_cpu(), time.monotonic() - start
    for source in sources:
        source.stop()
    rows = sorted(((after[t] - before.get(t, 0.0)) / elapsed * 1000, names.get(t, str(t))) for t in after)
    count = sum(map(len, frames))
    print(f"device threads: {count / elapsed:,.0f} events/s; CPU ms/s: "
          + ", ".join(f"{n.split(':/')[0]} {v:.0f}" for v, n in reversed(rows) if v > 0.5))
    return frames


def engine(frames: list[list], reps: int) -> None:
    from puppeteer.face.controls import FaceState
    from puppeteer.mapping.engine import MappingEngine
    from puppeteer.mapping.space import mapping_space
    folder = Path(tempfile.mkdtemp())
    rig = _rig()
    files = []
    for d in rig.devices():
        path = folder / d.mapping
        path.write_text(rig.without_record_action(d.shipped.read_text(encoding="utf-8")), encoding="utf-8")
        files.append(path)
    stamps = [max((e.timestamp for e in fr), default=0.0) for fr in frames]
    nows = [max(stamps[:i + 1]) + 0.003 for i in range(len(frames))]
    count = sum(map(len, frames))

    def run(trace: bool) -> tuple[float, str]:
        state = FaceState(mapping_space())
        eng = MappingEngine(state)
        eng.load(*files)
        seen: list = []
        eng.observe(seen.append)
        digest = hashlib.sha256()
        cpu = time.thread_time()
        for events, now in zip(frames, nows):
            eng.step(events, now)
            if trace:
                digest.update(state.levels.tobytes())
                digest.update(repr(sorted(state.expressions.items())).encode())
        return time.thread_time() - cpu, digest.hexdigest()[:16]

    times = [run(False)[0] for _ in range(reps)]
    print(f"mapping engine: {count} events in {len(frames)} steps, median {statistics.median(times) / count * 1e6:.1f}"
          f" us CPU/event; state trace {run(True)[1]}")


def pad(reps: int) -> None:
    from puppeteer.inputs.hid.descriptor import parse
    from puppeteer.inputs.hid.pad import PadModel
    from puppeteer.inputs.hid.profile import profile_for
    from puppeteer.inputs.hid.replay import parse_recording
    rec = parse_recording((ROOT / "devices" / "recordings" / "dualshock4-demo.txt").read_text())[0]
    profile = profile_for(rec.vendor_id, rec.product_id, fallback_name="pad")
    reports = [list(r) for _, r in rec.events] * 5

    def run(trace: bool) -> tuple[float, str]:
        model = PadModel(profile.name, parse(rec.descriptor), profile)
        digest = hashlib.sha256()
        cpu = time.thread_time()
        for i, report in enumerate(reports):
            events = model.feed(report, float(i))
            if trace:
                digest.update(repr(events).encode())
        return time.thread_time() - cpu, digest.hexdigest()[:16]

    times = [run(False)[0] for _ in range(reps)]
    print(f"HID pad model: median {statistics.median(times) / len(reports) * 1e6:.1f} us CPU/report; "
          f"events hash {run(True)[1]}")


def take(frames: list[list], reps: int) -> None:
    from puppeteer.face.controls import FaceState
    from puppeteer.mapping.space import mapping_space
    from puppeteer.takes.recorder import TakeRecorder
    try:
        from puppeteer.pipeline.frame import Frame
    except ImportError:
        from puppeteer.app.frame import Frame  # type: ignore[no-redef]
    space = mapping_space()
    state = FaceState(space)
    count = sum(map(len, frames))
    hooks, writers = [], []
    for _ in range(reps):
        recorder = TakeRecorder(space, Path(tempfile.mkdtemp()) / "bench.jsonl")
        recorder.start()
        writer = recorder.writer
        assert writer is not None
        tid = writer._thread.native_id
        before, cpu = _thread_cpu().get(tid, 0.0), time.thread_time()
        for i, events in enumerate(frames):
            recorder.on_frame(Frame(i, i / 45, state, events))
        hooks.append(time.thread_time() - cpu)
        writer.wait_until(lambda: not writer.queued, 30.0)
        writers.append(_thread_cpu().get(tid, 0.0) - before)
        recorder.stop()
    print(f"take recording: median {statistics.median(hooks) / count * 1e6:.1f} us CPU/event in the frame hook, "
          f"{statistics.median(writers) / count * 1e6:.1f} us in the writer thread")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=4.0, help="device run and capture (default 4)")
    parser.add_argument("--reps", type=int, default=5, help="repetitions of each timing (default 5)")
    parser.add_argument("--save", metavar="FILE", help="keep the captured event stream in FILE")
    parser.add_argument("--load", metavar="FILE", help="time the engine and the take on this stream")
    args = parser.parse_args()
    print(f"{ROOT}  load average {os.getloadavg()[0]:.2f}")
    frames = device_threads(args.seconds)
    if args.save:
        Path(args.save).write_text(json.dumps([[list(_fields(e)) for e in fr] for fr in frames]))
    if args.load:
        from puppeteer.inputs.events import ControlEvent
        frames = [[ControlEvent(*e) for e in fr] for fr in json.loads(Path(args.load).read_text())]
    engine(frames, args.reps)
    pad(args.reps)
    take(frames, args.reps)
    return 0


if __name__ == "__main__":
    sys.exit(main())
