"""Median frame time of the headless renderer at 1280x720 with 4x MSAA (the live app's budget).

Measures what a live frame costs on the GL side: upload of the posed vertices and normals, then
backdrop + skin + eyes composed by FrameRenderer and resolved, with glFinish so the GPU (here
llvmpipe) work is inside the timing. Uses the default head when it exists, else the test head.
Besides wall-clock times it reports the process CPU time per frame (llvmpipe's threads
included): on a shared machine the wall time depends on what else runs, the CPU time much less.

    PYTHONPATH=. python3 scripts/bench_render.py [--size 1280x720] [--samples 4] [--frames 200] [--json]
        [--set jaw_open=1 ...]   # a pose of the default rig (solved once; the mouth's inside shows)
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from puppeteer.face.geometry import incidence, vertex_normals  # noqa: E402
from puppeteer.render import Camera, FaceScene, FrameRenderer, headless_context, parse_size  # noqa: E402
from puppeteer.render.offscreen import portrait_points  # noqa: E402


def load_mesh():
    try:
        from puppeteer.face.head import build_head
        return build_head(lod=0), "default head"
    except ImportError:
        sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
        from tests.headless import egg_head
        return egg_head(), "test ellipsoid head"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1280x720")
    parser.add_argument("--samples", type=int, default=4)
    parser.add_argument("--frames", type=int, default=200)
    parser.add_argument("--view", default="front")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=LEVEL",
                        help="pose the default rig (e.g. jaw_open=1) instead of the rest face")
    args = parser.parse_args()
    size = parse_size(args.size)
    mesh, name = load_mesh()
    rigid, base = None, mesh.vertices
    if args.sets:
        from puppeteer.cli.options import state_from_items
        from puppeteer.face.controls import default_space
        from puppeteer.face.rig import default_rig
        rig = default_rig(0)
        state = state_from_items(args.sets, default_space())
        mesh, base, rigid = rig.mesh, rig.solve(state), rig.rigid(state)
        name += " posed " + ",".join(args.sets)
    ctx = headless_context()
    scene = FaceScene(ctx, mesh)
    frames = FrameRenderer(ctx, size, args.samples)
    camera = Camera.preset(args.view, portrait_points(mesh), aspect=size[0] / size[1])
    inc = incidence(mesh.n_vertices, mesh.triangles)
    rng = np.random.default_rng(0)
    posed = [base + rng.normal(0, 0.02, mesh.vertices.shape) for _ in range(4)]
    normals = [vertex_normals(v, mesh.triangles, inc) for v in posed]
    times, cpu = [], []
    for i in range(args.frames + 10):
        pose = scene.eyes.gaze_rotations(np.sin(i * 0.1), np.cos(i * 0.07)) if scene.eyes else None
        c0, t0 = time.process_time(), time.perf_counter()
        scene.update(posed[i % 4], normals[i % 4], rigid=rigid)
        rect = frames.render(scene, camera, pose)
        ctx.finish()
        if i >= 10:
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
    ms = [t * 1000.0 for t in times]
    cpu_ms = [t * 1000.0 for t in cpu]
    q = statistics.quantiles(ms, n=20)
    result = {"mesh": name, "vertices": mesh.n_vertices, "triangles": mesh.n_triangles,
              "size": list(size), "samples": frames.target.samples, "view": args.view,
              "msaa_rect": list(rect) if rect else None, "frames": len(ms),
              "median_ms": statistics.median(ms), "p5_ms": q[0], "p95_ms": q[-1], "min_ms": min(ms),
              "cpu_median_ms": statistics.median(cpu_ms),
              "fps_at_median": 1000.0 / statistics.median(ms), "renderer": ctx.info["GL_RENDERER"]}
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"{name} ({mesh.n_vertices} vertices, {mesh.n_triangles} triangles), "
              f"{size[0]}x{size[1]}, {frames.target.samples}x MSAA, {args.view}, {result['renderer']}")
        print(f"median {result['median_ms']:.2f} ms ({result['fps_at_median']:.0f} fps), "
              f"p5 {q[0]:.2f} ms, p95 {q[-1]:.2f} ms, min {min(ms):.2f} ms over {len(ms)} frames; "
              f"CPU {result['cpu_median_ms']:.2f} ms/frame (median); MSAA rect {rect}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
