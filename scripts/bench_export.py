"""Export speed as a multiple of real time: the shared OpenFace clip rendered to H.264 at 1280x720.

For each configuration (frame rate, antialiasing mode: ``fxaa`` the default, no MSAA then FXAA
3.11, against ``msaa4`` as the live window draws and export did before, x264 preset, and the
render loop: ``serial`` solves, draws and reads one frame after the other, written here as the
comparison; ``pipelined`` solves the next frame while llvmpipe draws this one and reads into
reused buffers, what ``puppeteer export`` does) it renders ``--seconds`` of the clip (pipelined:
with ``export_take`` exactly as ``puppeteer export --video`` does),
``--repeat`` times with the configurations interleaved (so a change in the machine's load hits
all of them alike), and reports medians of

- the wall-clock speed: seconds of video per second of export (above 1 is faster than real time),
- the CPU seconds per video second, of this process (llvmpipe's threads included) plus FFmpeg's:
  on a shared machine the wall time depends on what else runs, the CPU time much less; with C
  cores free, ``C / cpu_per_video_second`` is the speed the export reaches on an idle machine.

    PYTHONPATH=. python3 scripts/bench_export.py [--seconds 10] [--size 1280x720] [--repeat 3] [--json]
        [--only fxaa,msaa4] [--fps 30] [--default-loop]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from puppeteer.render.offscreen import parse_size  # noqa: E402
from puppeteer.takes.export import ExportResult, export_take  # noqa: E402
from puppeteer.takes.openface import load_openface  # noqa: E402
from puppeteer.takes.player import TakePlayer  # noqa: E402
from puppeteer.takes.render import TakeRenderer, frame_count  # noqa: E402
from puppeteer.takes.video import VideoWriter  # noqa: E402

CLIP = next((p for p in (ROOT.parent / "shared", ROOT.parent.parent / "shared")
             if (p / "data" / "openface").is_dir()), ROOT.parent / "shared") / "data" / "openface" / "2people_60fps_p0.csv"
CONFIGS = [(30, "fxaa", "ultrafast", True), (30, "msaa4", "ultrafast", True), (30, "msaa2-fxaa", "ultrafast", True),
           (30, "msaa2", "ultrafast", True), (30, "none", "ultrafast", True), (30, "msaa4", "ultrafast", False),
           (60, "fxaa", "ultrafast", True), (60, "msaa4", "ultrafast", True), (30, "fxaa", "veryfast", True)]


def cpu_seconds() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)   # FFmpeg, once it has exited
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def serial_export(take, video: Path, fps: float, size, aa: str, preset: str, start: float,
                  end: float) -> ExportResult:
    """The export without pipelining: each frame posed, drawn, read back and written in turn."""
    player, origin = TakePlayer(take), float(take.times[0])
    n = frame_count(end - start, fps)
    with TakeRenderer(size, aa=aa) as renderer:
        writer = VideoWriter(video, renderer.size, fps, preset=preset)
        began = time.perf_counter()
        try:
            for i in range(n):
                writer.write(renderer.render_raw(player.state_at(origin + start + i / fps)))
        finally:
            writer.close()
        return ExportResult(n, time.perf_counter() - began, n / fps)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="seconds of the clip to export")
    parser.add_argument("--size", default="1280x720")
    parser.add_argument("--repeat", type=int, default=3, help="runs of every configuration (medians reported)")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--only", default=None, metavar="AA,...", help="only these antialiasing modes")
    parser.add_argument("--fps", type=int, default=None, help="only configurations at this frame rate")
    parser.add_argument("--default-loop", action="store_true", help="only the pipelined loop and ultrafast")
    args = parser.parse_args()
    size = parse_size(args.size)
    take = load_openface(CLIP)
    cores = len(os.sched_getaffinity(0))
    configs = [c for c in CONFIGS if (args.only is None or c[1] in args.only.split(","))
               and (args.fps is None or c[0] == args.fps) and (not args.default_loop or (c[3] and c[2] == "ultrafast"))]
    runs: dict[tuple, list[dict]] = {c: [] for c in configs}
    with tempfile.TemporaryDirectory() as tmp:
        export_take(take, video=Path(tmp) / "warm.mp4", fps=30, size=size, end=0.5, progress=False)
        for _ in range(args.repeat):
            for config in configs:
                fps, aa, preset, pipelined = config
                load = os.getloadavg()[0]
                cpu0 = cpu_seconds()
                if pipelined:
                    result = export_take(take, video=Path(tmp) / "out.mp4", fps=fps, size=size, aa=aa,
                                         preset=preset, start=5.0, end=5.0 + args.seconds, progress=False)
                else:
                    result = serial_export(take, Path(tmp) / "out.mp4", fps, size, aa, preset, 5.0,
                                           5.0 + args.seconds)
                cpu = (cpu_seconds() - cpu0) / result.video_seconds
                runs[config].append({"frames": result.frames, "wall_s": result.seconds, "speed": result.speed,
                                     "cpu": cpu, "load": load, "mb": (Path(tmp) / "out.mp4").stat().st_size / 1e6})
    rows = []
    for (fps, aa, preset, pipelined), got in runs.items():
        med = lambda key: statistics.median(r[key] for r in got)  # noqa: E731
        rows.append({"fps": fps, "aa": aa, "preset": preset, "loop": "pipelined" if pipelined else "serial",
                     "frames": got[0]["frames"], "runs": len(got), "wall_s": round(med("wall_s"), 2),
                     "speed_x_real_time": round(med("speed"), 2), "speeds": [round(r["speed"], 2) for r in got],
                     "cpu_s_per_video_s": round(med("cpu"), 2), "idle_speed_x": round(cores / med("cpu"), 2),
                     "load": round(med("load"), 2), "mb": round(med("mb"), 2)})
    if args.json:
        print(json.dumps({"size": list(size), "cores": cores, "rows": rows}, indent=2))
        return 0
    print(f"export of {args.seconds:g} s of the OpenFace clip at {size[0]}x{size[1]} on {cores} cores, "
          f"medians of {args.repeat} interleaved runs")
    print(f"{'fps':>4} {'aa':>10} {'preset':>10} {'loop':>9} {'frames':>6} {'wall s':>7} {'x real time':>11} "
          f"{'CPU s/video s':>13} {'x on idle':>9} {'load':>5} {'MB':>5}")
    for r in rows:
        print(f"{r['fps']:>4} {r['aa']:>10} {r['preset']:>10} {r['loop']:>9} {r['frames']:>6} {r['wall_s']:>7} "
              f"{r['speed_x_real_time']:>11} {r['cpu_s_per_video_s']:>13} {r['idle_speed_x']:>9} "
              f"{r['load']:>5} {r['mb']:>5}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
