"""Which threads ran, and in what code, during each slow frame of a soak recorded under perf.

The soak itself can say how much CPU each thread used around a slow frame (50 ms resolution,
10 ms ticks) and how much the host stole, but not what the threads were doing. Run the soak
under ``perf record`` on the monotonic clock, then this script lines the samples up with the
frames over 50 ms in the soak's JSON (``t0_monotonic`` and each frame's time into the run):

    perf record -a -e cpu-clock -F 997 -k mono -o soak.perf -- \\
        env PYTHONPATH=. python3 scripts/soak.py --duration 600 --realtime 10 --json soak.json
    python3 scripts/soak_perf.py soak.json soak.perf [--over 50] [--threads 6]

With ``-a`` every process is sampled, the idle task too (``swapper``), so a frame in which both
CPUs took almost no samples at all is one where the host had paused the whole machine.

For each slow frame it prints the samples in it per thread id (llvmpipe's rasterisers by name;
Python's threads are all ``python3`` to perf) and where they fell: ``JIT`` (llvmpipe's compiled
shaders: anonymous executable memory), ``mesa`` (the driver), ``LLVM`` (compiling a shader),
``python``, ``numpy``, or the kernel function. With ``cpu-clock`` a CPU the host has taken away
takes no samples, so a frame with far fewer samples than two cores' worth was mostly not run.
"""

from __future__ import annotations

import argparse
import bisect
import collections
import json
import shutil
import subprocess
import sys


def where(location: str) -> str:
    """The kind of code a sample's ``sym (dso)`` text points into."""
    if "perf-" in location and ".map" in location:
        return "JIT"
    if "swrast" in location or "libgallium" in location:
        return "mesa"
    if "LLVM" in location:
        return "LLVM"
    if "kernel.kallsyms" in location:
        return "kernel:" + location.split()[0].split("+")[0]
    if "libpython" in location:
        return "python"
    if "numpy" in location or "scipy" in location:
        return "numpy"
    return location.rsplit("/", 1)[-1].rstrip(")")


def samples(perf_data: str) -> list[tuple[float, str, str]]:
    """(time, thread, kind of code) of every sample, sorted by time."""
    out = subprocess.run(["perf", "script", "-i", perf_data, "-F", "comm,tid,time,ip,sym,dso"],
                         capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise SystemExit(f"soak_perf: perf script could not read {perf_data}: {out.stderr.strip().splitlines()[-1:]}")
    return parse(out.stdout)


def parse(text: str) -> list[tuple[float, str, str]]:
    """``perf script -F comm,tid,time,ip,sym,dso`` lines as (time, thread, kind of code)."""
    rows = []
    for line in text.splitlines():
        parts = line.split()
        stamp = next((k for k, p in enumerate(parts) if p.endswith(":") and p[:-1].replace(".", "").isdigit()), None)
        if stamp is None or stamp < 2:
            continue
        thread = f"{' '.join(parts[:stamp - 1])}:{parts[stamp - 1]}"
        location = " ".join(parts[stamp + 2:]) if len(parts) > stamp + 2 else ""
        rows.append((float(parts[stamp][:-1]), thread, where(location)))
    rows.sort()
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("soak_json")
    parser.add_argument("perf_data")
    parser.add_argument("--over", type=float, default=50.0, help="frames over this many ms (default 50; "
                        "the JSON lists every frame over 50 ms)")
    parser.add_argument("--threads", type=int, default=6, help="threads shown per frame")
    args = parser.parse_args()
    if shutil.which("perf") is None:
        print("soak_perf: perf is not installed (apt-get install linux-perf)", file=sys.stderr)
        return 2
    try:
        result = json.loads(open(args.soak_json, encoding="utf-8").read())
        t0 = float(result["t0_monotonic"])
        frames = [(float(f[0]), float(f[1]), float(f[2])) for f in result["over_50"]]
    except (OSError, ValueError, KeyError, IndexError, TypeError) as exc:
        print(f"soak_perf: {args.soak_json} is not a soak JSON with t0_monotonic and over_50 "
              f"(written by scripts/soak.py --json): {exc}", file=sys.stderr)
        return 2
    rows = samples(args.perf_data)
    times = [r[0] for r in rows]
    if not rows or times[-1] < t0:
        print(f"soak_perf: {args.perf_data} has no samples after the soak's start "
              "(recorded with -k mono around the same run?)", file=sys.stderr)
        return 2
    for ms, steal, at in frames:
        if ms <= args.over:
            continue
        end = t0 + at
        a, b = bisect.bisect_left(times, end - ms / 1000.0), bisect.bisect_right(times, end)
        per: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
        for _, thread, kind in rows[a:b]:
            per[thread][kind] += 1
        print(f"{ms:.1f} ms at {at:.2f} s, host steal {steal * 1000:.0f} ms: {b - a} samples "
              f"(two busy cores would give about {2 * ms:.0f})")
        for thread, kinds in sorted(per.items(), key=lambda kv: -sum(kv[1].values()))[:args.threads]:
            print(f"    {thread:24s} {sum(kinds.values()):4d}  "
                  + ", ".join(f"{k} {n}" for k, n in kinds.most_common(5)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
