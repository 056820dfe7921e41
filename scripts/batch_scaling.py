"""Images per second of ``puppeteer batch`` with 1 and with 2 pool workers, interleaved.

    python scripts/batch_scaling.py [--items 40] [--rounds 3] [--sizes 256x256,512x512]
                                    [--workers 1,2] [--vs /work/main]

For each size, rounds alternate 1 worker, 2 workers, 1, 2, ... on the same items (a fresh
output folder each time) so a change in the machine's load hits both alike. With ``--vs DIR``
each of those runs is followed by the same run with the puppeteer of the checkout DIR (the "A"
side: the starting main), and the ratios this checkout / DIR are printed per worker count.
Every run is a process of its own (``--one``), so both sides pay the same start-up and each
imports only its own checkout's package.

A round's rate is the steady state: images after each worker's first two (start-up, rig, GL
context and shaders are paid once per worker, not per image) over the time they took; the
total rate with start-up is shown beside it, with the CPU time the workers spent per image and
how many cores the workers and this process kept busy (CPU seconds over wall seconds): on a
machine shared with other work, the CPU cost per image and the cores busy say whether a second
worker adds overhead or idles even when the load hides its speed-up. Two figures come from
sampling the workers' threads in /proc every 10 ms: "workers idle", the share of samples in
which a worker had no thread running or waiting for a core (waiting for the disk, the result
queue or its next item: a core it left idle by its own doing), and "demand", the mean number
of the workers' threads running or runnable (at most the cores), the cores they would keep
busy on a machine of their own. Prints the medians and the ratio of each pair, and the load.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]

SPEC = """\
[batch]
design = "random"
samples = {items}
seed = 11
[factors]
"au:AU12" = {{ uniform = [0.0, 1.0] }}
"au:AU4" = {{ uniform = [0.0, 1.0] }}
"au:AU26" = {{ uniform = [0.0, 1.0] }}
view = ["front", "three-quarter"]
size = "{size}"
"""


class WorkerCpu:
    """CPU seconds (user + system, every thread) the pool's worker processes have used (not the
    resource tracker's, which ``spawn`` starts beside them). The children are looked up again
    only until all the workers are seen: scanning /proc for them at every image took CPU from
    the very workers being measured."""

    def __init__(self, workers: int) -> None:
        import psutil
        self.psutil = psutil
        self.workers = workers
        self.children: dict[int, object] = {}
        self.last: dict[int, float] = {}

    def __call__(self) -> float:
        if len(self.children) < self.workers:
            for child in self.psutil.Process().children(recursive=True):
                try:
                    if "spawn_main" in " ".join(child.cmdline()):     # not the resource tracker
                        self.children.setdefault(child.pid, child)
                except self.psutil.Error:
                    pass
        for pid, child in self.children.items():
            try:
                times = child.cpu_times()           # type: ignore[attr-defined]
                self.last[pid] = times.user + times.system
            except self.psutil.Error:
                pass                                # gone: its last reading stands
        return sum(self.last.values())


class IdleSampler(threading.Thread):
    """Every ``interval`` seconds, how many of the workers have no thread running or waiting for
    a core (state R in /proc/PID/task/*/stat): a worker with none is idle by its own doing
    (waiting on a file, the result queue, the next item), whatever the machine's load; a worker
    that is only waiting for a core other work holds is not counted. The figure the load does
    not move much: the share of the workers' time they left a core they could have had idle."""

    def __init__(self, meter: WorkerCpu, interval: float = 0.01) -> None:
        super().__init__(daemon=True)
        self.meter, self.interval = meter, interval
        self.samples: list[tuple[float, int, int]] = []        # (time, workers seen, idle ones)
        self.stop = threading.Event()

    def run(self) -> None:
        while not self.stop.wait(self.interval):
            pids = list(self.meter.children)
            running = [_runnable(pid) for pid in pids]
            self.samples.append((time.perf_counter(), len(pids), sum(1 for r in running if not r), sum(running)))

    def _window(self, start: float, end: float) -> list[tuple[float, int, int, int]]:
        return [s for s in self.samples if start <= s[0] <= end and s[1]]

    def idle(self, start: float, end: float) -> float:
        """The workers' mean idle share between ``start`` and ``end``."""
        window = self._window(start, end)
        return sum(s[2] for s in window) / max(sum(s[1] for s in window), 1)

    def demand(self, start: float, end: float, cores: int) -> float:
        """The mean number of the workers' threads running or runnable, at most ``cores``: the
        cores they would keep busy with the machine to themselves (an estimate: a wait for the
        disk or the queue does not lengthen with the load as the drawing does)."""
        window = self._window(start, end)
        return sum(min(s[3], cores) for s in window) / max(len(window), 1)


def _runnable(pid: int) -> int:
    """How many threads of process ``pid`` are running or waiting for a core (a gone one: 0)."""
    try:
        tasks = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return 0
    count = 0
    for task in tasks:
        try:
            with open(f"/proc/{pid}/task/{task}/stat") as fh:
                count += fh.read().rpartition(")")[2].split()[0] == "R"
        except OSError:
            continue
    return count


def one_round(size: str, items_n: int, workers: int) -> dict:
    """One pool run of ``items_n`` items at ``size``: steady and total images/s, the workers'
    CPU ms per image and the cores the workers (and workers + this process) kept busy."""
    from puppeteer.batch.design import expand
    from puppeteer.batch.job import Job
    from puppeteer.batch.pool import run_pool
    from puppeteer.batch.spec import read_spec
    with tempfile.TemporaryDirectory() as out:
        spec = Path(out) / "spec.toml"
        spec.write_text(SPEC.format(items=items_n, size=size))
        items = list(expand(read_spec(spec)).items)
        for sub in ("images", "rows"):
            (Path(out) / sub).mkdir()
        jobs = [Job(i, None, out) for i in items]
        meter = WorkerCpu(workers)
        sampler = IdleSampler(meter)
        sampler.start()
        start = time.perf_counter()
        stamps, cpu, own = [], [], []
        for outcome in run_pool(jobs, workers):
            if outcome.error:
                raise SystemExit(f"failed: {outcome.error}")
            stamps.append(time.perf_counter())
            cpu.append(meter())
            own.append(time.process_time())
        sampler.stop.set()
        skip = 2 * workers
        wall = stamps[-1] - stamps[skip - 1]
        used = cpu[-1] - cpu[skip - 1]
        parent = own[-1] - own[skip - 1]
        return {"steady": (len(stamps) - skip) / wall, "total": len(stamps) / (stamps[-1] - start),
                "cpu_ms": 1000 * used / (len(stamps) - skip), "busy": used / wall,
                "busy_all": (used + parent) / wall, "idle": sampler.idle(stamps[skip - 1], stamps[-1]),
                "demand": sampler.demand(stamps[skip - 1], stamps[-1], os.cpu_count() or 1)}


def run_one(tree: Path, size: str, items: int, workers: int) -> dict:
    """``one_round`` in a process of its own that imports puppeteer from ``tree``."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    done = subprocess.run([sys.executable, __file__, "--one", f"{size},{items},{workers}", "--tree", str(tree)],
                          env=env, cwd=tree, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"{tree}: {done.stderr.strip().splitlines()[-1] if done.stderr.strip() else done.returncode}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def line(label: str, r: dict) -> str:
    return (f"{label}: {r['steady']:.2f} images/s steady, {r['total']:.2f} with start-up, "
            f"{r['cpu_ms']:.0f} CPU ms per image, {r['busy']:.2f} cores busy "
            f"({r['busy_all']:.2f} with the parent), workers idle {100 * r['idle']:.0f} %, demand {r['demand']:.2f} cores, load {os.getloadavg()[0]:.2f}")


def median(runs: list[dict], key: str) -> float:
    return statistics.median(r[key] for r in runs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--items", type=int, default=40)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--sizes", default="256x256,512x512")
    parser.add_argument("--workers", default="1,2", help="worker counts, comma-separated")
    parser.add_argument("--vs", type=Path, help="a checkout to compare with (the A side), interleaved")
    parser.add_argument("--tree", type=Path, default=HERE, help=argparse.SUPPRESS)
    parser.add_argument("--one", help=argparse.SUPPRESS)         # SIZE,ITEMS,WORKERS: one round, as JSON
    args = parser.parse_args()
    if args.one:
        size, items, workers = args.one.split(",")
        print(json.dumps(one_round(size, int(items), int(workers))))
        return
    counts = [int(w) for w in args.workers.split(",")]
    trees = {"this": HERE} | ({"vs": args.vs.resolve()} if args.vs else {})
    print(f"load average before: {os.getloadavg()}, cores: {os.cpu_count()}; trees: {trees}")
    for size in args.sizes.split(","):
        runs: dict[tuple[str, int], list[dict]] = {(t, w): [] for t in trees for w in counts}
        for r in range(args.rounds):
            for workers in counts:
                for name, tree in trees.items():
                    result = run_one(tree, size, args.items, workers)
                    runs[name, workers].append(result)
                    print(line(f"{size} round {r + 1} {name} workers {workers}", result), flush=True)
        for (name, workers), rs in runs.items():
            print(f"{size}: {name}, {workers} worker(s): median {median(rs, 'steady'):.2f} images/s, "
                  f"{median(rs, 'cpu_ms'):.0f} CPU ms per image, {median(rs, 'busy'):.2f} cores busy "
                  f"({median(rs, 'busy_all'):.2f} with the parent), workers idle {100 * median(rs, 'idle'):.0f} %, "
                  f"demand {median(rs, 'demand'):.2f} cores")
        for name in trees:
            if 1 in counts and 2 in counts:
                ratios = [b["steady"] / a["steady"] for a, b in zip(runs[name, 1], runs[name, 2])]
                print(f"{size}: {name}: 2 workers / 1 worker, pair ratios {', '.join(f'{x:.2f}' for x in ratios)}, "
                      f"median {statistics.median(ratios):.2f}", flush=True)
        if "vs" in trees:
            for workers in counts:
                ratios = [b["steady"] / a["steady"] for a, b in zip(runs["vs", workers], runs["this", workers])]
                print(f"{size}: {workers} worker(s): this / {trees['vs']}, pair ratios "
                      f"{', '.join(f'{x:.2f}' for x in ratios)}, median {statistics.median(ratios):.2f}", flush=True)
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
