"""Export speed as a multiple of real time: the shared OpenFace clip rendered to H.264 at 1280x720.

For each configuration (frame rate, MSAA samples, x264 preset) it renders ``--seconds`` of the
clip with ``export_take`` exactly as ``puppeteer export --video`` does and reports

- the wall-clock speed: seconds of video per second of export (above 1 is faster than real time),
- the CPU seconds per video second, of this process (llvmpipe's threads included) plus FFmpeg's:
  on a shared machine the wall time depends on what else runs, the CPU time much less; with C
  cores free, ``C / cpu_per_video_second`` is the speed the export reaches on an idle machine.

    PYTHONPATH=. python3 scripts/bench_export.py [--seconds 10] [--size 1280x720] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from puppeteer.render.offscreen import parse_size  # noqa: E402
from puppeteer.takes.export import export_take  # noqa: E402
from puppeteer.takes.openface import load_openface  # noqa: E402

CLIP = next((p for p in (ROOT.parent / "shared", ROOT.parent.parent / "shared")
             if (p / "data" / "openface").is_dir()), ROOT.parent / "shared") / "data" / "openface" / "2people_60fps_p0.csv"
CONFIGS = [(30, 4, "veryfast"), (30, 4, "ultrafast"), (30, 0, "veryfast"), (60, 4, "veryfast"), (60, 0, "ultrafast")]


def cpu_seconds() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)   # FFmpeg, once it has exited
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="seconds of the clip to export")
    parser.add_argument("--size", default="1280x720")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    size = parse_size(args.size)
    take = load_openface(CLIP)
    cores = len(os.sched_getaffinity(0))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        export_take(take, video=Path(tmp) / "warm.mp4", fps=30, size=size, end=0.5, progress=False)
        for fps, samples, preset in CONFIGS:
            load = os.getloadavg()[0]
            cpu0 = cpu_seconds()
            result = export_take(take, video=Path(tmp) / "out.mp4", fps=fps, size=size, samples=samples,
                                 preset=preset, start=5.0, end=5.0 + args.seconds, progress=False)
            cpu = (cpu_seconds() - cpu0) / result.video_seconds
            rows.append({"fps": fps, "samples": samples, "preset": preset, "frames": result.frames,
                         "wall_s": round(result.seconds, 2), "speed_x_real_time": round(result.speed, 2),
                         "cpu_s_per_video_s": round(cpu, 2), "idle_speed_x": round(cores / cpu, 2),
                         "load_before": round(load, 2), "mb": round((Path(tmp) / "out.mp4").stat().st_size / 1e6, 2)})
    if args.json:
        print(json.dumps({"size": list(size), "cores": cores, "rows": rows}, indent=2))
        return 0
    print(f"export of {args.seconds:g} s of the OpenFace clip at {size[0]}x{size[1]} on {cores} cores")
    print(f"{'fps':>4} {'MSAA':>4} {'preset':>10} {'frames':>6} {'wall s':>7} {'x real time':>11} "
          f"{'CPU s/video s':>13} {'x on idle':>9} {'load':>5} {'MB':>5}")
    for r in rows:
        print(f"{r['fps']:>4} {r['samples']:>4} {r['preset']:>10} {r['frames']:>6} {r['wall_s']:>7} "
              f"{r['speed_x_real_time']:>11} {r['cpu_s_per_video_s']:>13} {r['idle_speed_x']:>9} "
              f"{r['load_before']:>5} {r['mb']:>5}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
