"""``puppeteer bench [--json] [--repeat N] [--no-wrinkles]``: solver timings and Table 1 as ratios.

The full solve is timed with the wrinkles and bulges of paper 4 and, beside it, without them;
``--no-wrinkles`` times only the frame without.

See puppeteer.bench for what each row measures. Timings are medians with the p10-p90 spread over
``--repeat`` runs (Table 1 uses a quarter as many, its first rows are slow); all variants of a
table run interleaved in one process, so compare rows within one run rather than across runs.
"""

from __future__ import annotations

import argparse
import json

from puppeteer import bench
from puppeteer.cli import options
from puppeteer.errors import UserError
from puppeteer.face import rig as face_rig


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--repeat", type=int, default=200, metavar="N", help="timed runs per measurement (default 200)")
    parser.add_argument("--lod", type=int, action="append", choices=options.LODS, metavar="N",
                        help=f"levels of detail to time (repeatable; default all of {', '.join(map(str, options.LODS))})")
    options.add_face_argument(parser)
    parser.add_argument("--no-wrinkles", dest="wrinkles", action="store_false",
                        help="time the frame without wrinkles and bulges only")


def print_text(report: dict, face: str = "the default head") -> None:
    m = report["machine"]
    first_row = report["solve"][0] if report["solve"] else {}
    print(f"puppeteer bench: {m['cpus']} cpus, Python {m['python']}, numpy {m['numpy']}; "
          f"all {first_row.get('controls', '')} controls at {report['level']} (muscles, lips, jaw, eyelids), "
          f"{report['combine']} scheme, dc {report['dc']}, {report['repeat']} runs")
    wrinkles = report["wrinkles"]
    print(f"full solve including vertex normals, {'with' if wrinkles else 'without'} wrinkles, per level of detail"
          + (" (and without them):" if wrinkles else ":"))
    print(f"  {'lod':>3} {'vertices':>8} {'triangles':>9} {'pairs':>7} {'median ms':>9} {'p10-p90 ms':>15}"
          f" {'solve':>7} {'normals':>7} {'us/vertex':>9}" + (f" {'no wrinkles':>11}" if wrinkles else ""))
    for r in report["solve"]:
        print(f"  {r['lod']:>3} {r['vertices']:>8} {r['triangles']:>9} {r['pairs']:>7} {r['median_ms']:>9.3f}"
              f" {r['p10_ms']:>7.3f}-{r['p90_ms']:<7.3f} {r['solve_median_ms']:>7.3f} {r['normals_median_ms']:>7.3f}"
              f" {r['us_per_vertex']:>9.4f}" + (f" {r['no_wrinkles_median_ms']:>11.3f}" if wrinkles else ""))
    rows = report["solve"]
    first = next((r for r in rows if r["lod"] == 0), None)
    if first is not None:
        verdict = "met" if first["median_ms"] <= 1.0 else "NOT met"
        what = "with wrinkles" if wrinkles else "without wrinkles"
        print(f"  target, full solve of {face} ({what}) at or under 1 ms median: {verdict} "
              f"({first['median_ms']:.3f} ms)")
    if len(rows) > 1:
        growth = rows[-1]["us_per_vertex"] / rows[0]["us_per_vertex"]
        shape = "falls: sub-linear" if growth < 0.95 else "flat: linear" if growth <= 1.25 else "grows: super-linear"
        print(f"  cost per vertex from lod {rows[0]['lod']} to lod {rows[-1]['lod']}: x{growth:.2f} ({shape})")
    t = report["table1"]
    print(f"paper's Table 1 on {face} ({t['vertices']} vertices, {t['corners']} triangle corners), "
          f"deformation + normals only:")
    print(f"  {'':58} {'median ms':>9} {'p10-p90 ms':>15} {'fps':>8} {'ratio':>6}   paper")
    for r in t["rows"]:
        paper = f"{r['paper_fps']:.1f} fps, {r['paper_ratio']:.2f}" if "paper_fps" in r else ""
        print(f"  {r['label']:<58} {r['median_ms']:>9.3f} {r['p10_ms']:>7.3f}-{r['p90_ms']:<7.3f}"
              f" {r['fps']:>8.0f} {r['ratio']:>6.2f}   {paper}")
    print(f"  (b), (c) and (d) compute the same face to {t['agreement_cm']:.1e} cm (d: away from the lips, which follow their B-spline surface); (a), without the cut-off,"
          f" differs by up to {t['before_differs_cm']:.2g} cm where zones reach past their flagged regions;"
          f" (d) without wrinkles, as the paper's rows")


def run(args: argparse.Namespace) -> int:
    if args.repeat < 1:
        raise UserError(f"--repeat {args.repeat} must be at least 1")
    if args.face:
        if args.lod:
            raise UserError("--lod is for the default head; a --face RIGDIR has its own mesh (drop --lod)")
        rigs = [options.face_rig_from_args(args)]
        table_rig = rigs[0]
    else:
        lods = sorted(set(args.lod or options.LODS))
        rigs = [face_rig.default_rig(lod) for lod in lods]
        table_rig = rigs[0] if lods[0] == 0 else face_rig.default_rig(0)
    report = bench.run(rigs, args.repeat, table_rig, args.wrinkles)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print_text(report, f"the face in {args.face}" if args.face else "the default head")
    return 0
