"""``puppeteer batch SPEC.toml --out DIR``: a stimulus set of exactly controlled face images.

The spec (docs/batch.md) names factors and a design; every item becomes a PNG in DIR/images
(RGBA over ``background = "transparent"``) and a row of DIR/metadata.parquet (with
DIR/metadata.csv) holding its factors, the solver's control levels, ARKit's 52 blendshape
weights and the landmarks' image positions. A rerun skips what is done. Exit status 0
when every item is written, 1 when some failed (each named in the summary), 2 for a bad spec
or option, 130 when interrupted.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from puppeteer.batch.run import ENGINES


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("spec", type=Path, metavar="SPEC.toml", help="the batch spec (docs/batch.md)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder (created)")
    parser.add_argument("--limit", type=int, default=None, metavar="N", help="only the first N items")
    parser.add_argument("--engine", default="process", metavar="|".join(ENGINES),
                        help="process: a pool on this machine (default); dask: a dask.distributed cluster")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="worker processes of the process engine (default: one per core; 0: render in "
                             "this process)")
    parser.add_argument("--scheduler", default=None, metavar="ADDR",
                        help="the dask scheduler's address, e.g. tcp://10.0.0.5:8786")
    parser.add_argument("--gather", action="store_true",
                        help="dask workers send the images back to be written here (no shared folder)")
    parser.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from puppeteer.batch.run import run_batch
    from puppeteer.errors import UserError
    if args.limit is not None and args.limit < 1:
        raise UserError(f"--limit {args.limit}: give at least 1")
    summary = run_batch(args.spec, args.out, limit=args.limit, engine=args.engine, workers=args.workers,
                        scheduler=args.scheduler, gather=args.gather, progress=args.progress)
    for line in summary.lines(args.out):
        print(line, file=sys.stderr if line.startswith(("failed", "interrupted")) else sys.stdout)
    if summary.interrupted:
        return 130
    return 0 if summary.complete else 1
