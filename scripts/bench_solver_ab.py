"""A/B the full frame of the default head (``puppeteer bench``'s): this tree against another one.

On a shared, noisy machine one timing says little, and two runs of ``puppeteer bench`` a minute
apart less still. This script loads both trees' ``puppeteer`` packages into one process (each
tree imported on its own; its rig keeps its own modules), then times the frame (every control at
0.5, parallel scheme, wrinkles, vertex normals) alternately A, B, B, A, ... so that load hits
both alike, and reports the medians, their ratio and the spread of the ratio over rounds, with
each part of the frame (the stages' methods wrapped with perf_counter) side by side. Before
timing it checks that both compute the same face: random poses, all three schemes, with and
without wrinkles, three step sizes; the largest difference must stay within ``--tolerance``.
``--poses 0`` skips that check, to compare trees whose faces differ on purpose (other muscles or
a denser head): each tree is timed at every one of its own controls at 0.5.

    git archive main puppeteer configs shaders devices | (mkdir -p /tmp/main && tar -x -C /tmp/main)
    PYTHONPATH=. python3 scripts/bench_solver_ab.py /tmp/main [--rounds 10] [--frames 200] [--poses 30]

A benchmark, not a test: it prints numbers (and exits 1 only if the faces differ).
"""

from __future__ import annotations

import argparse
import collections
import gc
import sys
import time
from pathlib import Path

import numpy as np


def load(root: str):
    """The default rig (lod 0) of the tree at ``root``, imported apart from any other tree."""
    for name in [m for m in sys.modules if m == "puppeteer" or m.startswith("puppeteer.")]:
        del sys.modules[name]
    sys.path.insert(0, root)
    try:
        from puppeteer.face.rig import default_rig
        return default_rig(0)
    finally:
        sys.path.remove(root)


def largest_difference(a, b, poses: int, seed: int = 1) -> float:
    rng = np.random.default_rng(seed)
    worst = 0.0
    for i in range(poses):
        levels = np.where(rng.random(len(a.low)) < rng.uniform(0.2, 1.0), rng.uniform(a.low, a.high), 0.0)
        if i % 5 == 0:
            levels = np.round(levels * 5) / 5                    # exact multiples of dc
        for scheme in ("parallel", "sequential", "sum"):
            for wrinkles in (True, False):
                for dc in (0.2, 0.07, 1.0):
                    va = a.solve(levels, combine=scheme, dc=dc, wrinkles=wrinkles)
                    vb = b.solve(levels, combine=scheme, dc=dc, wrinkles=wrinkles)
                    worst = max(worst, float(np.abs(va - vb).max()))
    return worst


def instrument(rig) -> dict[str, float]:
    """Wrap the parts of a frame; returns the dict they add their seconds to."""
    spent: dict[str, float] = collections.defaultdict(float)

    def wrap(obj, name: str, label: str) -> None:
        inner = getattr(obj, name)

        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                spent[label] += time.perf_counter() - start
        setattr(obj, name, timed)

    muscles, *others = rig.stages
    wrap(muscles, "add_rest_step", "muscles, first step (rest field)")
    wrap(muscles.full, "_step", "muscles, later steps")
    for stage in others:
        label, own = type(stage).__name__, type(stage).__dict__
        steps = [n for n in ("add_step", "add_rest_step") if n in own] or ["add_displacement"]
        for name in steps:
            wrap(stage, name, f"{label}, steps")
        for name in ("carry", "finish"):
            if name in own:
                wrap(stage, name, f"{label}.{name}")
    wrap(rig.wrinkle_field, "apply", "wrinkles")
    return spent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("other", help="root of the tree to compare with (A); this tree is B")
    parser.add_argument("--rounds", type=int, default=10)
    parser.add_argument("--frames", type=int, default=200, help="frames of each tree per round")
    parser.add_argument("--poses", type=int, default=30, help="random poses for the check (0: skip it)")
    parser.add_argument("--tolerance", type=float, default=1e-6, help="cm")
    args = parser.parse_args()
    here = str(Path(__file__).resolve().parents[1])
    rigs = [load(str(Path(args.other).resolve())), load(here)]
    if args.poses:
        worst = largest_difference(*rigs, args.poses)
        print(f"largest difference over {args.poses} poses x 3 schemes x 3 dc x wrinkles on/off: {worst:.3e} cm")
        if worst > args.tolerance:
            print(f"the trees compute different faces (over {args.tolerance:g} cm)")
            return 1
    spent = [instrument(rig) for rig in rigs]
    levels = [np.full(len(rig.controls), 0.5) for rig in rigs]   # the trees may differ in muscles
    outs = [np.empty_like(rig.mesh.vertices) for rig in rigs]
    parts = [collections.defaultdict(list) for _ in rigs]
    clock = time.perf_counter
    for rig, out, pose in zip(rigs, outs, levels):
        for _ in range(30):
            rig.normals(rig.solve(pose, out=out))
    ratios = []
    gc.disable()
    try:
        for _ in range(args.rounds):
            frames = ([], [])
            for i in range(args.frames):
                for j in ((0, 1) if i % 2 == 0 else (1, 0)):
                    rig, out, table = rigs[j], outs[j], spent[j]
                    table.clear()
                    t0 = clock()
                    vertices = rig.solve(levels[j], out=out)
                    t1 = clock()
                    rig.normals(vertices)
                    t2 = clock()
                    frames[j].append(t2 - t0)
                    row = parts[j]
                    for name, seconds in table.items():
                        row[name].append(seconds)
                    row["vertex normals"].append(t2 - t1)
                    row["the rest (levels, schedule, loop)"].append(t1 - t0 - sum(table.values()))
                    row["frame"].append(t2 - t0)
            ratios.append(np.median(frames[1]) / np.median(frames[0]))
    finally:
        gc.enable()
    print(f"{'median us':36s} {'A':>9s} {'B':>9s} {'B/A':>6s}")
    for name in parts[0]:
        a, b = (np.median(p[name]) * 1e6 for p in parts)
        print(f"{name:36s} {a:9.1f} {b:9.1f} {b / a:6.3f}")
    p10, p50, p90 = np.percentile(ratios, [10, 50, 90])
    print(f"frame B/A per round: median {p50:.3f} (p10 {p10:.3f}, p90 {p90:.3f}) over {args.rounds} rounds "
          f"of {args.frames} frames each")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
