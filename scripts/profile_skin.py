"""What each term of the skin's fragment shader, and each pass of a frame, costs on this renderer.

The default head at 1280x720, front view, a smile with the jaw open (wrinkles, teeth and the
mouth's inside all on screen), drawn as ``puppeteer live`` draws it. Each variant is a renderer
of its own in one GL context, built with skin.frag (or the frame) changed in one way; the
variants are timed round by round, interleaved, so that a loaded machine slows them alike.
Reported per variant: the median CPU time of a frame (the process's, so llvmpipe's rasteriser
threads count; on a shared machine this moves less than wall time) and the median wall time,
both from the start of drawing to ``glFinish``, and the difference from the full frame.

    PYTHONPATH=. python3 scripts/profile_skin.py [--rounds 40] [--size 1280x720] [--json]

A measurement, not a test. On a GPU the differences are near zero: the same command shows it.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from puppeteer import resources  # noqa: E402
from puppeteer.face.controls import FaceState  # noqa: E402
from puppeteer.face.rig import default_rig  # noqa: E402
from puppeteer.mapping.space import mapping_space  # noqa: E402
from puppeteer.render.context import headless_context  # noqa: E402
from puppeteer.render.offscreen import OffscreenRenderer, parse_size  # noqa: E402

POSE = {"zygomatic_major_left": 0.7, "zygomatic_major_right": 0.7, "jaw_open": 0.35,
        "frontalis_inner_left": 0.6, "frontalis_inner_right": 0.6,
        "corrugator_supercilii_left": 0.4, "corrugator_supercilii_right": 0.4}

# variant -> (how skin.frag is changed, renderer keyword arguments)
SKIN = "skin.frag"
# The least any frame costs: every pixel of the frame written once (a clear), nothing drawn.
FLOOR_CLEAR = "floor: clear the frame, no face (each pixel written once)"
VARIANTS = {
    "full frame (fxaa)": (None, {"samples": 0, "fxaa": True}),
    "skin: no brow hairs (plain colour in the band)": (
        lambda s: s.replace("0.85 + 0.15 * sin(gl_FragCoord.x * 2.3 + 7.0 * v_brow.x + 3.0 * sin(gl_FragCoord.y * 0.9))", "1.0"),
        {"samples": 0, "fxaa": True}),
    "skin: no brow band at all": (lambda s: s.replace("#ifdef NO_BROW", "#if 1"), {"samples": 0, "fxaa": True}),
    "skin: no per-pixel wrinkle relighting": (
        lambda s: s.replace("    if (v_facet > 0.002 && gl_FrontFacing) {", "    if (false) {"),
        {"samples": 0, "fxaa": True}),
    "skin: no sRGB encode": (lambda s: s.replace("f_colour = vec4(encode_srgb(c), 1.0);", "f_colour = vec4(c, 1.0);"),
                             {"samples": 0, "fxaa": True}),
    "skin: the interpolated colour only (do-nothing shader)": (
        lambda s: s[:s.index("void main()")] + "void main() { f_colour = vec4(v_shade.rgb + 1e-9 * (v_facet"
        " + v_tint.x + v_position.x + v_brow.x + v_brow_shade.x), 1.0); }\n",
        {"samples": 0, "fxaa": True}),
    "no fxaa pass (aa none)": (None, {"samples": 0, "fxaa": False}),
    "msaa4 (the live default before)": (None, {"samples": 4, "fxaa": False}),
    "fxaa at render scale 0.75, Catmull-Rom upscale (9 fetches)": (
        None, {"samples": 0, "fxaa": True, "scale": 0.75, "upscale": "catmull-rom"}),
    "fxaa at render scale 0.75, bilinear upscale (1 fetch)": (
        None, {"samples": 0, "fxaa": True, "scale": 0.75, "upscale": "bilinear"}),
    "fxaa at render scale 0.5, bilinear upscale": (
        None, {"samples": 0, "fxaa": True, "scale": 0.5, "upscale": "bilinear"}),
    "floor: do-nothing shader, no fxaa": (
        lambda s: s[:s.index("void main()")] + "void main() { f_colour = vec4(v_shade.rgb + 1e-9 * (v_facet"
        " + v_tint.x + v_position.x + v_brow.x + v_brow_shade.x), 1.0); }\n",
        {"samples": 0, "fxaa": False}),
    FLOOR_CLEAR: (None, {"samples": 0, "fxaa": False}),
}


def build(ctx, rig, size, change, kwargs):
    original = resources.shader
    target = kwargs.pop("shader", SKIN)
    if change is not None:
        resources.shader = lambda name: change(original(name)) if name == target else original(name)
    try:
        scale, upscale = kwargs.pop("scale", 1.0), kwargs.pop("upscale", None)
        renderer = OffscreenRenderer(rig.mesh, size, ctx=ctx, **kwargs)
        if upscale is not None:
            renderer.frames.upscale = upscale
        renderer.frames.set_scale(scale)
        return renderer
    finally:
        resources.shader = original


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=40)
    parser.add_argument("--size", default="1280x720")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    size = parse_size(args.size)
    ctx = headless_context()
    rig = default_rig(0)
    state = FaceState(mapping_space())
    for name, value in POSE.items():
        state.set(name, value)
    levels = rig.levels(state)
    posed = rig.frame(levels)
    renderers = {name: build(ctx, rig, size, change, dict(kw)) for name, (change, kw) in VARIANTS.items()}
    for r in renderers.values():
        r.scene.update(posed.vertices, posed.normals, posed.facets, rigid=rig.rigid(levels))
    camera = next(iter(renderers.values())).camera("front")
    cpu = {name: [] for name in renderers}
    wall = {name: [] for name in renderers}
    for round_ in range(args.rounds + 3):
        for name, r in renderers.items():
            ctx.finish()
            c0, w0 = time.process_time(), time.perf_counter()
            if name == FLOOR_CLEAR:
                r.frames.target.resolved.clear(0.2, 0.2, 0.2, 1.0, depth=1.0)
            else:
                r.frames.render(r.scene, camera, r.pose())
            ctx.finish()
            if round_ >= 3:                      # shader compiles and first uploads aside
                cpu[name].append(time.process_time() - c0)
                wall[name].append(time.perf_counter() - w0)
    base = next(iter(renderers))
    rows = []
    for name in renderers:
        c, w = float(np.median(cpu[name]) * 1e3), float(np.median(wall[name]) * 1e3)
        rows.append({"variant": name, "cpu_ms": round(c, 2), "wall_ms": round(w, 2),
                     "cpu_vs_full_ms": round(c - float(np.median(cpu[base]) * 1e3), 2)})
    if args.json:
        print(json.dumps({"renderer": ctx.info["GL_RENDERER"], "size": list(size), "rows": rows}))
    else:
        print(f"{ctx.info['GL_RENDERER']}, {size[0]}x{size[1]}, {args.rounds} interleaved rounds, medians")
        print(f"{'variant':52s} {'CPU ms':>8s} {'wall ms':>8s} {'CPU vs full':>12s}")
        for row in rows:
            print(f"{row['variant']:52s} {row['cpu_ms']:8.2f} {row['wall_ms']:8.2f} {row['cpu_vs_full_ms']:+12.2f}")
    for r in renderers.values():
        r.release()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
