"""Soak the live app: the offscreen loop for a while with three fast devices, a take and faults.

    PYTHONPATH=. python3 scripts/soak.py                      # 10 minutes, the full fault schedule
    PYTHONPATH=. python3 scripts/soak.py --duration 60        # the CI length
    PYTHONPATH=. python3 scripts/soak.py --duration 600 --write-docs   # regenerate docs/reliability.md

Prints the report (frames, frame time median / p99 / max after the warm-up, events in, applied
and dropped with their reasons per device, memory, the take's completeness, every fault with
what the overlay said) and exits 1 when a target is missed (docs/reliability.md lists them),
2 on a usage error. As root it runs in a private mount namespace so the take can go on a small
tmpfs that it fills up; elsewhere the take writer's fault hook injects ENOSPC instead.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=600.0, help="seconds (default 600)")
    parser.add_argument("--warmup", type=float, default=5.0, help="seconds left out of the targets (default 5)")
    parser.add_argument("--size", default="640x360", help="frame size WxH (default 640x360)")
    parser.add_argument("--msaa", type=int, default=0, help="MSAA samples (default 0)")
    parser.add_argument("--fps", type=float, default=45.0, help="pace the loop to this rate (default 45)")
    parser.add_argument("--disk", default="auto", choices=("auto", "tmpfs", "hook"),
                        help="where the take goes: a tmpfs it fills, or the writer's ENOSPC hook")
    parser.add_argument("--nice", type=int, default=None, help="run at this niceness (e.g. -10: the show first)")
    parser.add_argument("--realtime", type=int, default=0, metavar="PRIO",
                        help="run with SCHED_RR at this priority (1..99; needs root): the show before other jobs")
    parser.add_argument("--no-faults", action="store_true", help="no fault injection")
    parser.add_argument("--only", metavar="FAULT[,FAULT]", default="",
                        help="inject only these faults, as often as they fit (e.g. broken-mapping-file)")
    parser.add_argument("--json", metavar="FILE", help="also write the result as JSON")
    parser.add_argument("--write-docs", action="store_true", help="regenerate the table in docs/reliability.md")
    args = parser.parse_args(argv)
    from tools.soak.disk import private_mounts
    namespaced = args.disk != "hook" and private_mounts()     # before any thread starts
    from puppeteer.errors import UserError
    from puppeteer.render.offscreen import parse_size
    from tools.soak import report
    from tools.soak.run import SoakOptions, run_soak
    try:
        size = parse_size(args.size)
        if not 0 <= args.realtime <= 99:
            raise UserError(f"--realtime {args.realtime} is out of range 1..99")
        if args.duration < 20:
            raise UserError(f"--duration {args.duration:g} is too short for the fault schedule; at least 20 s")
        only = tuple(_fault(name) for name in args.only.split(",") if name.strip())
        options = SoakOptions(duration=args.duration, warmup=args.warmup, size=size, msaa=args.msaa, fps=args.fps,
                              disk=args.disk, faults=not args.no_faults, namespaced=namespaced,
                              nice=args.nice, realtime=args.realtime, only=only)
        result = run_soak(options)
    except UserError as exc:
        print(f"soak: {exc}", file=sys.stderr)
        return 2
    for line in report.lines(result):
        print(line)
    if args.json:
        report.dump_json(result, Path(args.json))
    if args.write_docs:
        command = "PYTHONPATH=. python3 scripts/soak.py " + " ".join(argv if argv is not None else sys.argv[1:])
        report.write_docs(result, ROOT / "docs" / "reliability.md", command.strip())
    return 0 if report.passed(result) else 1


def _fault(text: str) -> str:
    from puppeteer.errors import UserError
    from tools.soak.faults import fault_name, fault_names
    name = fault_name(text)
    if name is None:
        raise UserError(f"--only: no fault named {text.strip()!r}; the faults are: "
                        + ", ".join(n.replace(" ", "-") for n in fault_names()))
    return name


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main())
