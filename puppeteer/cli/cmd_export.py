"""``puppeteer export``: a take as video, PNG frames, CSV or MIDI; the posed mesh as OBJ; the rig as JSON.

``export TAKE --video OUT.mp4 [--fps 30|60] [--size WxH]`` renders the take offscreen to H.264
(docs/takes.md), ``--frames DIR`` to a PNG sequence, ``--csv OUT.csv`` writes one row per frame
and one column per control, ``--midi OUT.mid`` the take's control events as CC automation. TAKE
may be an OpenFace 2 CSV file (``export clip.csv --video out.mp4``) or, with ``--mapping``, a MIDI
file played through that mapping.

``--obj FILE.obj [--set NAME=LEVEL ...] [--expression ...] [--au ...] [--combine ...]`` writes the
face as posed by the solver, with vertex normals and one group per region (a triangle belongs to
the region most of its corners are in), so Blender shows the paper's regions as separate parts.
Corners at the wrinkles' inner feet get normals of their own (the shading fix of paper 4, as the
renderer does it): OBJ faces index normals per corner, so no vertex has to be split. ``--rig FILE.json`` writes
mesh, regions and muscles in the schema of docs/rig-json.md. Both may be given at once.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from puppeteer import outputs
from puppeteer.cli import export_outputs, options
from puppeteer.errors import UserError
from puppeteer.face import controls as face_controls
from puppeteer.face.mesh import REGIONS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("take", nargs="?", type=Path, metavar="TAKE",
                        help="a take file or an OpenFace CSV to export (with --video/--frames/--csv/--midi)")
    parser.add_argument("--video", type=Path, metavar="OUT.mp4", help="render the take to video: .mp4/.mkv/.mov H.264; with --background transparent .mov (ProRes 4444) or .webm (VP9) with alpha")
    parser.add_argument("--frames", type=Path, metavar="DIR", help="render the take to a PNG sequence in DIR")
    parser.add_argument("--csv", type=Path, metavar="OUT.csv", help="one row per frame, one column per control")
    parser.add_argument("--midi", type=Path, metavar="OUT.mid", help="the take's control events as a MIDI file")
    parser.add_argument("--pc2", type=Path, metavar="OUT.pc2",
                        help="the take's solved vertices at --fps as a PC2 point cache (Blender's Mesh Cache "
                             "modifier), with the rest mesh as OUT.obj beside it in the same vertex order")
    parser.add_argument("--gltf", type=Path, metavar="OUT.glb",
                        help="glTF 2.0 binary: the face with morph targets, eyes and teeth as nodes; with TAKE "
                             "also an animation of the morph weights, eyes and jaw at --fps")
    parser.add_argument("--targets", default="arkit", metavar="arkit|controls",
                        help="the glTF's morph targets: ARKit's 52 blendshapes (default) or one per face control")
    parser.add_argument("--livelink", type=Path, metavar="OUT.csv",
                        help="the take as ARKit's 52 blendshapes in a Live Link Face CSV (Unreal, Blender, Maya)")
    parser.add_argument("--fps", type=float, default=30.0, help="frames per second of the video (default 30)")
    parser.add_argument("--size", default="1280x720", metavar="WxH", help="video size (default 1280x720)")
    parser.add_argument("--aa", default=None, metavar="MODE",
                        help="antialiasing: fxaa (default: no MSAA, then FXAA; fastest with smooth edges), "
                             "msaa4 (as the live window), msaa2, msaa2-fxaa, msaa8, none")
    parser.add_argument("--samples", type=int, default=None,
                        help="MSAA samples per pixel, the same as --aa msaaN (0 for none)")
    parser.add_argument("--preset", default="ultrafast", help="x264 speed preset: ultrafast (default, fastest), superfast, veryfast (smaller files), ...")
    parser.add_argument("--view", default="front", help="camera preset the head pose turns from (default front)")
    parser.add_argument("--start", type=float, default=0.0, metavar="S", help="export from S seconds")
    parser.add_argument("--end", type=float, default=None, metavar="S", help="export up to S seconds")
    parser.add_argument("--au-scale", default="auto", help="AU scale of an OpenFace TAKE and of --au levels: "
                                                          "auto, 5 (raw 0..5) or 1")
    parser.add_argument("--min-confidence", type=float, default=0.5, metavar="C",
                        help="OpenFace rows tracked with confidence below C hold the last good row (default 0.5)")
    parser.add_argument("--head", default="centre", help="OpenFace head pose: centre (from the clip's median) or camera")
    parser.add_argument("--mapping", dest="mappings", action="append", default=[], type=Path, metavar="FILE",
                        help="mapping for a .mid TAKE, or to remap a take's events (repeatable)")
    parser.add_argument("--port", default=None, help="device name the .mid's events carry (to match a mapping)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--obj", type=Path, metavar="FILE.obj", help="write the posed mesh as Wavefront OBJ")
    parser.add_argument("--rig", type=Path, metavar="FILE.json", help="write mesh, regions and muscles as JSON")
    parser.add_argument("--lod", type=int, default=0, choices=options.LODS, help="level of detail (default 0)")
    options.add_background_argument(parser)
    export_outputs.add_argument(parser)
    options.add_face_argument(parser)
    options.add_pose_arguments(parser, au_scale=False)


def triangle_regions(region: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(M,) region of each triangle: the one shared by two or three corners, else the lowest."""
    r = region[triangles].astype(np.int64)
    majority = np.where((r[:, 0] == r[:, 1]) | (r[:, 0] == r[:, 2]), r[:, 0],
                        np.where(r[:, 1] == r[:, 2], r[:, 1], r.min(axis=1)))
    return majority


def obj_text(vertices: np.ndarray, normals: np.ndarray, triangles: np.ndarray, region: np.ndarray,
             header: list[str], facets: np.ndarray | None = None) -> str:
    """The OBJ document; ``facets`` (N,) gives the triangles around wrinkle feet corner normals."""
    lines = [f"# {h}" for h in header] + ["o puppeteer_face"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in vertices]
    lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in normals]
    normal_index = triangles + 1
    if facets is not None and np.any(facets > 0):
        touched = np.flatnonzero((facets[triangles] > 0).any(axis=1))
        from puppeteer.face import geometry  # noqa: PLC0415 - scipy.sparse only when an OBJ is written
        own = geometry.corner_normals(vertices, triangles[touched], normals, facets).reshape(-1, 3)
        lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in own]
        normal_index[touched] = len(normals) + 1 + np.arange(len(own)).reshape(-1, 3)
    groups = triangle_regions(region, triangles)
    for number, name in REGIONS.items():
        pick = groups == number
        if pick.any():
            lines.append(f"g {name}")
            lines += [f"f {a}//{na} {b}//{nb} {c}//{nc}"
                      for (a, b, c), (na, nb, nc) in zip(triangles[pick] + 1, normal_index[pick])]
    return "\n".join(lines) + "\n"


def write(path: Path, text: str, overwrite: bool = False, option: str = "output") -> None:
    with outputs.replacing(path, overwrite, option) as tmp:
        assert tmp is not None                     # a path in, a temporary path out
        try:
            tmp.write_text(text, encoding="utf-8")
        except OSError as exc:
            raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None


def run(args: argparse.Namespace) -> int:
    export_outputs.check(args)
    take_outputs = (args.video, args.frames, args.csv, args.midi, args.pc2, args.livelink)
    if args.take is not None or any(o is not None for o in take_outputs):
        export_take(args)
        if args.obj is None and args.rig is None:
            return 0
    elif args.gltf is not None:
        export_gltf(None, args)
        if args.obj is None and args.rig is None:
            return 0
    if args.obj is None and args.rig is None:
        raise UserError("nothing to export; give TAKE with --video/--frames/--csv/--midi/--pc2/--livelink/--gltf, "
                        "--gltf FILE.glb, --obj FILE.obj and/or --rig FILE.json")
    options.check_combine_argument(args.combine)
    state = options.state_from_args(args, face_controls.default_space())
    rig = options.face_rig_from_args(args)
    if args.obj is not None:
        posed = rig.frame(state, args.combine, dc=args.dc, wrinkles=args.wrinkles)
        options.note_undriven(state, rig.controls)
        levels = ", ".join(f"{k}={v:g}" for k, v in state.as_dict().items()) or "neutral"
        wrinkles = "on" if args.wrinkles else "off"
        header = ["puppeteer posed face", f"level of detail {rig.mesh.lod}, combine {args.combine}, dc {args.dc:g}, "
                  f"wrinkles {wrinkles}",
                  f"levels: {levels}", "units cm, +y up, +z out of the face, subject's right at -x"]
        write(args.obj, obj_text(posed.vertices, posed.normals, rig.mesh.triangles, rig.mesh.region, header,
                                 posed.facets), args.overwrite, "--obj")
        print(f"wrote {args.obj} ({rig.mesh.n_vertices} vertices, {rig.mesh.n_triangles} triangles)")
    if args.rig is not None:
        from puppeteer.face.rig import rig_document  # noqa: PLC0415 - the face model only once the arguments are checked
        write(args.rig, json.dumps(rig_document(rig)), args.overwrite, "--rig")
        print(f"wrote {args.rig} ({rig.mesh.n_vertices} vertices, {len(rig.muscles)} muscles)")
    return 0


def export_take(args: argparse.Namespace) -> None:
    from puppeteer.cli.cmd_play import load
    from puppeteer.render.background import parse_backdrop
    from puppeteer.render.size import parse_size
    from puppeteer.takes.render import choose_antialias
    from puppeteer.takes.video import codec_for

    if args.take is None:
        raise UserError("--video, --frames, --csv and --midi export a take: give TAKE (a take file or OpenFace CSV)")
    if not any(o is not None for o in (args.video, args.frames, args.csv, args.midi, args.pc2, args.livelink,
                                       args.gltf)):
        raise UserError(f"nothing to export from {args.take}; give --video OUT.mp4, --frames DIR, --csv OUT.csv, "
                        "--midi OUT.mid, --pc2 OUT.pc2, --livelink OUT.csv or --gltf OUT.glb")
    if not 1 <= args.fps <= 240:
        raise UserError(f"bad --fps {args.fps:g}; expected 1..240 (30 or 60 for video)")
    backdrop = parse_backdrop(args.background)
    if args.video is not None:
        codec_for(args.video, backdrop.alpha, 20, args.preset)      # a container that cannot hold it: one line
    size = parse_size(args.size)
    aa = choose_antialias(args.aa, args.samples).name
    take = load(args)
    print(f"{args.take}: {take.summary()}")
    for problem in take.problems:
        print(f"note: {problem}")
    if args.csv is not None:
        from puppeteer.takes.csvfile import write_csv
        with outputs.replacing(args.csv, args.overwrite, "--csv") as tmp:
            assert tmp is not None
            n = write_csv(take, tmp)
        print(f"wrote {args.csv} ({take.n_frames} rows, {n} controls)")
    if args.livelink is not None:
        from puppeteer.takes.livelink import write_livelink
        rig = options.face_rig_from_args(args) if getattr(args, "face", None) else None
        with outputs.replacing(args.livelink, args.overwrite, "--livelink") as tmp:
            assert tmp is not None
            n = write_livelink(take, tmp, rig)
        print(f"wrote {args.livelink} ({n} rows, 52 ARKit shapes, head and eye angles; Live Link Face CSV)")
    if args.midi is not None:
        from puppeteer.takes.midifile import write_midi
        with outputs.replacing(args.midi, args.overwrite, "--midi") as tmp:
            assert tmp is not None
            tracks = write_midi(take, tmp)
        print(f"wrote {args.midi} ({len(take.events)} events on {tracks} tracks)")
    if args.pc2 is not None:
        export_point_cache(take, args)
    if args.gltf is not None:
        export_gltf(take, args)
    if args.video is not None or args.frames is not None:
        from puppeteer.takes.export import export_take as render
        with outputs.replacing(args.video, args.overwrite, "--video") as video:
            result = render(take, video, args.frames, args.fps, size, preset=args.preset, view=args.view,
                            start=args.start, end=args.end, progress=not args.quiet,
                            rig=options.face_rig_from_args(args) if args.face else None, aa=aa,
                            backdrop=backdrop)
        where = " and ".join(str(p) for p in (args.video, args.frames) if p is not None)
        print(f"wrote {where} ({result.frames} frames at {args.fps:g} fps, {size[0]}x{size[1]}, {aa}, background {backdrop}, "
              f"{result.seconds:.1f} s, {result.speed:.2f}x real time)")


def export_point_cache(take, args: argparse.Namespace) -> None:
    """``--pc2 OUT.pc2``: the cache, and the rest mesh as OUT.obj in the cache's vertex order."""
    from puppeteer.takes.pointcache import rest_obj_text, take_vertices, write_pc2

    rig = options.face_rig_from_args(args)
    rest = args.pc2.with_suffix(".obj")
    header = ["puppeteer rest mesh for the point cache " + args.pc2.name,
              "vertex order = the cache's; units cm, +y up, +z out of the face, subject's right at -x"]
    write(rest, rest_obj_text(rig.mesh.vertices, rig.mesh.triangles, header))
    samples = write_pc2(args.pc2, take_vertices(take, rig, args.fps, args.start, args.end), rig.mesh.n_vertices)
    print(f"wrote {args.pc2} ({samples} frames of {rig.mesh.n_vertices} points at {args.fps:g} fps) and {rest}")


def export_gltf(take, args: argparse.Namespace) -> None:
    """``--gltf OUT.glb``: the face (and with a take, its animation at --fps) as binary glTF."""
    from puppeteer.takes.gltf import GltfScene, write_glb

    rig = options.face_rig_from_args(args)
    space = take.space if take is not None else face_controls.default_space()
    scene = GltfScene(rig, space, args.targets, iris=getattr(args, "iris", None))
    animation = scene.take_animation(take, args.fps, args.start, args.end) if take is not None else None
    write_glb(scene.document(animation), args.gltf)
    what = f", an animation of {animation['frames']} frames at {args.fps:g} fps" if animation else ""
    print(f"wrote {args.gltf} ({rig.mesh.n_vertices} vertices, {len(scene.targets)} {args.targets} morph targets{what})")
