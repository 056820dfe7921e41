"""Benchmark of the live app: frames per second and event-to-swap latency in a window under Xvfb.

The real ``LiveApp`` in a real GLFW window (Mesa llvmpipe under Xvfb on a machine without a
GPU), at 1280x720 with the live default's FXAA (``--aa``, ``--msaa N``, ``--scale``), with every face control moving: a simulated nanoKONTROL2
sweeps all its faders and knobs (through the real MIDI adapter and mapping engine), and a
generated mapping spreads every control of the face over those 16 controls, so every frame
solves and draws a face that changed. Vsync is off so the loop runs as fast as it can.

Reported for each GUI setting (overlay on; nothing on screen but the face; overlay and panel):
frames per second, frame time median and p99, event-to-swap latency median and p99 (from the
adapter's timestamp to the buffer swap of the first frame that shows the event), the process
CPU time per frame (llvmpipe's rasteriser threads included: the number that the other work on a
shared machine disturbs least), where an event's latency goes (queue, frame, present) and the
median time of each phase of a frame. Targets: at least 60 fps, latency p99 at most 33 ms. With
``--json`` the same report as one JSON object, so the command runs unchanged on a GPU machine.

    PYTHONPATH=. python3 scripts/bench_live.py [--size 1280x720] [--aa fxaa | --msaa 4] [--scale 1|auto] [--frames 600] [--json]

Starts its own Xvfb when DISPLAY is not set. A benchmark, not a test: it asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import os
import select
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


def start_xvfb() -> subprocess.Popen:
    read_fd, write_fd = os.pipe()
    server = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1920x1080x24",
                               "-nolisten", "tcp"], pass_fds=(write_fd,),
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    text = b""
    while not text.endswith(b"\n"):
        ready, _, _ = select.select([read_fd], [], [], 20.0)
        chunk = os.read(read_fd, 32) if ready else b""
        if not chunk:
            raise SystemExit(f"Xvfb did not start (exit status {server.poll()})")
        text += chunk
    os.close(read_fd)
    os.environ["DISPLAY"] = ":" + text.decode().strip()
    return server


def all_controls_mapping(folder: Path) -> Path:
    """Every control of the face spread over the nanoKONTROL2's 16 faders and knobs."""
    from puppeteer.inputs import profiles
    from puppeteer.mapping.space import mapping_space
    profile = profiles.get("nanokontrol2")
    moving = [c.name for c in profile.controls.values() if c.type in ("fader", "knob")]
    names = mapping_space().names
    groups = {c: [] for c in moving}
    for i, name in enumerate(names):
        groups[moving[i % len(moving)]].append(name)
    lines = ['title = "bench: every control"', 'device = "nanokontrol2"', ""]
    for control, targets in groups.items():
        if targets:
            quoted = ", ".join(f'"{t}"' for t in targets)
            lines += ["[[map]]", f'control = "{control}"', f"targets = [{quoted}]", ""]
    path = folder / "bench-mapping.toml"
    path.write_text("\n".join(lines))
    return path


def measure(app, frames: int, warmup: int) -> dict:
    from puppeteer.app.stats import LatencyStats
    for _ in range(warmup):
        app.loop.step()
    stats = LatencyStats()
    app.loop.hooks = [h for h in app.loop.hooks if h is not app.loop.stats] + [stats]
    app.loop.stats = stats
    app.queue.drain()                              # events of the warm-up are not counted
    solves = app.loop.solves
    c0, t0 = time.process_time(), time.perf_counter()
    for _ in range(frames):
        app.loop.step()
    cpu = (time.process_time() - c0) / frames * 1000.0
    wall = time.perf_counter() - t0
    s = stats.summary()
    return {"fps": s.fps, "frame_median_ms": s.frame_median_ms, "frame_p99_ms": s.frame_p99_ms,
            "latency_median_ms": s.latency_median_ms, "latency_p99_ms": s.latency_p99_ms,
            "events": s.latency_events, "events_per_s": s.latency_events / wall,
            "frames_solved": app.loop.solves - solves, "cpu_ms_per_frame": cpu, "phases_ms": s.phases_ms,
            "latency_parts_ms": s.as_dict()["latency_parts_ms"],
            "fps_target_met": s.fps >= 60.0, "latency_target_ms": 33.0,
            "latency_target_met": s.latency_p99_ms <= 33.0}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1280x720")
    parser.add_argument("--aa", default="fxaa", help="antialiasing mode (default fxaa, the live default)")
    parser.add_argument("--msaa", type=int, default=None, help="MSAA samples instead of --aa (4: the default before)")
    parser.add_argument("--scale", default="1", help="render scale 0.25..1 or auto")
    parser.add_argument("--frames", type=int, default=600)
    parser.add_argument("--warmup", type=int, default=60)
    parser.add_argument("--rate", type=float, default=200.0, help="simulator ticks per second")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()

    server = start_xvfb() if not os.environ.get("DISPLAY") else None
    from puppeteer.app.live import LiveApp
    from puppeteer.app.show import DeviceSpec, Show
    from puppeteer.pipeline.surface import WindowSurface
    from puppeteer.render.offscreen import parse_size
    from puppeteer.render.scale import parse_scale

    size = parse_size(args.size)
    results = {}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            mapping = all_controls_mapping(Path(tmp))
            url = f"sim:nanokontrol2?pattern=sweep&rate={args.rate:g}&period=3"
            show = Show(path=None, title="bench", size=size, msaa=args.msaa, aa=args.aa,
                        scale=parse_scale(args.scale), vsync=False,
                        devices=(DeviceSpec(url, mapping, "sim nanoKONTROL2"),),
                        learn_mapping=Path(tmp) / "learned.toml")
            surface = WindowSurface(size, title="puppeteer bench", vsync=False)
            app = LiveApp(show, surface)
            try:
                app.devices.wait_connected(5.0)
                renderer = surface.ctx.info["GL_RENDERER"]
                for name, overlay, panel in (("overlay", True, False), ("face only", False, False),
                                             ("overlay + panel", True, True)):
                    app.overlay_visible, app.panel_visible = overlay, panel
                    results[name] = measure(app, args.frames, args.warmup)
            finally:
                app.close()
                surface.close()
    finally:
        if server is not None:
            server.terminate()
            server.wait(timeout=10)
    report = {"size": list(size), "aa": show.antialias.name, "scale": show.scale, "frames": args.frames, "renderer": renderer,
              "cores": os.cpu_count(), "load_average": os.getloadavg(), "runs": results}
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"live app, {size[0]}x{size[1]}, --aa {show.antialias.name}, scale {show.scale}, every control moving, window under Xvfb "
          f"({renderer}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f})")
    for name, r in results.items():
        fps_ok = "met" if r["fps_target_met"] else "NOT met"
        lat_ok = "met" if r["latency_target_met"] else "NOT met"
        print(f"  {name:16s} {r['fps']:6.1f} fps (target 60: {fps_ok}); frame median {r['frame_median_ms']:.2f} ms,"
              f" p99 {r['frame_p99_ms']:.2f} ms; CPU {r['cpu_ms_per_frame']:.1f} ms/frame")
        print(f"  {'':16s} latency median {r['latency_median_ms']:.2f} ms, p99 {r['latency_p99_ms']:.2f} ms over "
              f"{r['events']} events ({r['events_per_s']:.0f}/s) (target {r['latency_target_ms']:.2f} ms: {lat_ok});"
              f" solved {r['frames_solved']}/{args.frames} frames")
        print(f"  {'':16s} phases: " + ", ".join(f"{k} {v:.2f}" for k, v in r["phases_ms"].items()) + " ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
