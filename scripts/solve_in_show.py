"""What the solve costs inside the running show, against `puppeteer bench`'s figure.

Runs the issue's command (``puppeteer live --config configs/shows/demo.toml --offscreen --frames
N --fps 1000 --no-vsync --size 1280x720``) in this process ``--rounds`` times and times every
frame that solved: the wall time
of the pose (what ``--stats`` prints as the solve phase) and the frame thread's own CPU time
for it (``time.thread_time``: what neither another thread holding the interpreter lock nor
another process holding the core can add). Beside each run, the full solve as `puppeteer bench`
times it (``bench.solve_rows``, level of detail 0, the same head) in the same process. The
median of both, and their ratio to the bench, per run.

    PYTHONPATH=. python3 scripts/solve_in_show.py [--rounds 3] [--frames 200] [--levels]

``--levels`` times, instead, the bench's own frame (every control at 0.5, the same each call)
beside frames whose levels differ from 0.5 and change each call, as a show's do (thread CPU,
interleaved, no show): what part of the show's figure is other work, not the show.

Wall time over bench says how much the show adds; thread CPU over bench says how much of that
is the solve's own work costing more there (a cache the rasterizer's frame emptied, for one),
the rest being waiting (for the interpreter lock or a core). A measurement: it asserts nothing.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import statistics
import time

from puppeteer import bench
from puppeteer.cli.main import main
from puppeteer.face.rig import default_rig
from puppeteer.pipeline import compose

SKIP = 20             # solves at the start (shader compiles, first events) left out


def timed_poses() -> tuple[list[float], list[float]]:
    """Wrap ``Poser.pose`` so that every pose that solved is timed (wall, thread CPU)."""
    wall: list[float] = []
    cpu: list[float] = []
    original = compose.Poser.pose

    def pose(self, state):
        w, c, solves = time.perf_counter(), time.thread_time(), self.solves
        out = original(self, state)
        if self.solves != solves:
            wall.append(time.perf_counter() - w)
            cpu.append(time.thread_time() - c)
        return out

    compose.Poser.pose = pose
    return wall, cpu


def run_show(frames: int, wall: list[float], cpu: list[float]) -> tuple[float, float]:
    wall.clear()
    cpu.clear()
    with contextlib.redirect_stdout(io.StringIO()):
        main(["live", "--config", "configs/shows/demo.toml", "--offscreen", "--frames", str(frames),
              "--fps", "1000", "--no-vsync", "--size", "1280x720"])
    return statistics.median(wall[SKIP:]) * 1e3, statistics.median(cpu[SKIP:]) * 1e3


def levels_rounds(rounds: int, repeat: int = 150) -> None:
    import numpy as np  # noqa: PLC0415 - only this measurement builds level vectors
    rig = default_rig(0)
    n = len(rig.controls)
    out = np.empty_like(rig.mesh.vertices)
    half = np.full(n, 0.5)

    def moving(i: int) -> np.ndarray:      # every control on its own slow wave, 0.2..0.8
        return np.clip(0.5 + 0.3 * np.sin(i * 0.1 + np.arange(n)), 0.0, 1.0)

    held = moving(7)
    variants = {"bench (all 0.5, same each call)": lambda i: half, "one moved frame, same each call": lambda i: held,
                "levels changing each call": moving}
    for r in range(rounds):
        for name, levels in variants.items():
            times = []
            for i in range(repeat):
                lv = levels(i)
                c = time.thread_time()
                rig.normals(rig.solve(lv, out=out, wrinkles=True))
                times.append(time.thread_time() - c)
            print(f"round {r + 1}  {name:<34} thread CPU median {statistics.median(times) * 1e3:6.2f} ms", flush=True)


def main_() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--frames", type=int, default=200)
    parser.add_argument("--levels", action="store_true", help="the bench's frame against moving levels")
    args = parser.parse_args()
    if args.levels:
        levels_rounds(args.rounds)
        return
    wall, cpu = timed_poses()
    rig = default_rig(0)
    print("round  load   solve wall ms  thread CPU ms  bench ms  wall/bench  CPU/bench")
    for r in range(args.rounds):
        load = os.getloadavg()[0]
        w, c = run_show(args.frames, wall, cpu)
        b = bench.solve_rows([rig], 200)[0]["median_ms"]
        print(f"{r + 1:<5} {load:>5.2f} {w:>14.2f} {c:>14.2f} {b:>9.2f} {w / b:>11.2f} {c / b:>10.2f}", flush=True)


if __name__ == "__main__":
    main_()
