"""Images per second of ``puppeteer batch`` with 1 and with 2 pool workers, interleaved.

    python scripts/batch_scaling.py [--items 40] [--rounds 3] [--sizes 256x256,512x512]

For each size, rounds alternate 1 worker, 2 workers, 1, 2, ... on the same items (a fresh
output folder each time) so a change in the machine's load hits both alike. A round's rate is
the steady state: images after each worker's first two (start-up, rig, GL context and shaders
are paid once per worker, not per image) over the time they took; the total rate with
start-up is shown beside it, with the CPU time the workers spent per image and how many cores
they kept busy (psutil): on a machine shared with other work, the CPU cost per image says
whether a second worker adds overhead even when the load hides its speed-up. Prints the
medians and the ratio of each pair, and the load.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from puppeteer.batch.design import expand
from puppeteer.batch.job import Job
from puppeteer.batch.pool import run_pool
from puppeteer.batch.spec import read_spec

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


def worker_cpu() -> float:
    """CPU seconds (user + system) the live child processes (the pool's workers) have used."""
    import psutil
    total = 0.0
    for child in psutil.Process().children(recursive=True):
        try:
            times = child.cpu_times()
            total += times.user + times.system
        except psutil.Error:
            pass
    return total


def one_round(items, workers: int) -> tuple[float, float, float, float]:
    """(steady images/s, total images/s with start-up, the workers' CPU ms per image and the
    cores they kept busy in the steady state) of one pool run."""
    with tempfile.TemporaryDirectory() as out:
        for sub in ("images", "rows"):
            (Path(out) / sub).mkdir()
        jobs = [Job(i, None, out) for i in items]
        start = time.perf_counter()
        stamps, cpu = [], []
        for outcome in run_pool(jobs, workers):
            if outcome.error:
                raise SystemExit(f"failed: {outcome.error}")
            stamps.append(time.perf_counter())
            cpu.append(worker_cpu())
        skip = 2 * workers
        wall = stamps[-1] - stamps[skip - 1]
        used = cpu[-1] - cpu[skip - 1]
        steady = (len(stamps) - skip) / wall
        return steady, len(stamps) / (stamps[-1] - start), 1000 * used / (len(stamps) - skip), used / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--items", type=int, default=40)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--sizes", default="256x256,512x512")
    args = parser.parse_args()
    print(f"load average before: {os.getloadavg()}, cores: {os.cpu_count()}")
    with tempfile.TemporaryDirectory() as folder:
        for size in args.sizes.split(","):
            spec = Path(folder) / f"{size}.toml"
            spec.write_text(SPEC.format(items=args.items, size=size))
            items = list(expand(read_spec(spec)).items)
            rates: dict[int, list] = {1: [], 2: []}
            for r in range(args.rounds):
                for workers in (1, 2):
                    steady, total, cpu_ms, busy = one_round(items, workers)
                    rates[workers].append((steady, total, cpu_ms, busy))
                    print(f"{size} round {r + 1} workers {workers}: {steady:.2f} images/s steady, "
                          f"{total:.2f} with start-up, {cpu_ms:.0f} CPU ms per image, "
                          f"{busy:.2f} cores busy, load {os.getloadavg()[0]:.2f}", flush=True)
            ratios = [b[0] / a[0] for a, b in zip(rates[1], rates[2])]
            one = statistics.median(r[0] for r in rates[1])
            two = statistics.median(r[0] for r in rates[2])
            for workers in (1, 2):
                print(f"{size}: {workers} worker(s): median {statistics.median(r[2] for r in rates[workers]):.0f} "
                      f"CPU ms per image, {statistics.median(r[3] for r in rates[workers]):.2f} cores busy")
            print(f"{size}: median 1 worker {one:.2f} images/s, 2 workers {two:.2f} images/s, "
                  f"pair ratios {', '.join(f'{x:.2f}' for x in ratios)}, median ratio "
                  f"{statistics.median(ratios):.2f}", flush=True)
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
