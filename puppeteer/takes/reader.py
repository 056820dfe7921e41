"""Load a take file, including what a killed or failing recorder left behind.

Every complete line is a record; the last line of a file cut by a crash has no newline (or does
not parse) and is dropped, so a take killed mid-show loads up to its last frame on disk. A
damaged line anywhere else is skipped and named in ``Take.problems``; so are counts that do not
match the ``mark`` and ``end`` records. Only a file with no valid header is refused, with one
line saying what the file is instead.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from puppeteer.errors import UserError
from puppeteer.takes import format as fmt
from puppeteer.takes.take import Take, TakeEvent


def load_take(path: Path | str) -> Take:
    """Read a take file (docs/takes.md); UserError if it is not one."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise UserError(f"cannot read take {path}: {exc.strerror or exc}") from None
    return parse_take(data, path)


def _json(line: bytes):
    """One record's JSON; ValueError for junk and for nesting deeper than a record has (a line of
    200,000 ``[`` overflowed the decoder's stack)."""
    if _depth(line) > fmt.MAX_LINE_DEPTH:
        raise ValueError(f"nested more than {fmt.MAX_LINE_DEPTH} deep")
    try:
        return json.loads(line)
    except RecursionError:
        raise ValueError("nested too deep") from None


def _depth(line: bytes) -> int:
    """An upper bound on the line's JSON nesting: brackets open at once, strings not excluded
    (a bracket inside a string only makes the bound looser). Linear, and fast in C."""
    if line.count(b"[") + line.count(b"{") <= fmt.MAX_LINE_DEPTH:
        return 0
    depth = deepest = 0
    for byte in line:
        if byte in (0x5B, 0x7B):
            depth += 1
            deepest = max(deepest, depth)
        elif byte in (0x5D, 0x7D):
            depth -= 1
    return deepest


def _finite(x, what: str, low: float = -math.inf, high: float = math.inf) -> float:
    value = float(x)
    if not math.isfinite(value):
        raise ValueError(f"{what} {x!r} is not a finite number")
    if not low <= value <= high:
        raise ValueError(f"{what} {value:g} outside {low:g}..{high:g} (the limit of a take)")
    return value


def _header(line: bytes, path: Path) -> dict:
    try:
        rec = _json(line)
    except (ValueError, UnicodeDecodeError):
        rec = None
    if not isinstance(rec, dict) or rec.get("type") != "header" or rec.get("format") != fmt.FORMAT:
        raise UserError(f"{path}: not a puppeteer take (the first line is not a {fmt.FORMAT} header)")
    if rec.get("version") != fmt.VERSION:
        raise UserError(f"{path}: take format version {rec.get('version')!r} is not supported; valid: {fmt.VERSION}")
    targets = rec.get("targets")
    if not isinstance(targets, list) or not all(isinstance(t, str) for t in targets):
        raise UserError(f"{path}: take header has no list of target names")
    fps = rec.get("fps", 60.0)
    low, high = fmt.FPS_RANGE
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not low <= fps <= high:
        raise UserError(f"{path}: take header fps {fps!r} is not a frame rate in {low:g}..{high:g}")
    return rec


def parse_take(data: bytes, path: Path | str = "<take>") -> Take:
    path = Path(path)
    lines = data.split(b"\n")
    torn = lines.pop()           # after the last newline: empty, or a line the crash cut short
    if not lines:
        raise UserError(f"{path}: empty or cut before its header was complete; not a take")
    header = _header(lines[0], path)
    width = len(header["targets"])
    times: list[float] = []
    rows: list[list[float]] = []
    events: list[TakeEvent] = []
    gaps: list[dict] = []
    problems: list[str] = []
    end = None
    counted_frames = counted_events = 0   # frames and events written, seen or recorded as gaps
    for n, line in enumerate(lines[1:], 2):
        if not line.strip():
            continue
        try:
            rec = _json(line)
            kind = rec["type"]
            if kind == "frame":
                v = rec["v"]
                if len(v) != width:
                    raise ValueError(f"{len(v)} values for {width} targets")
                row = [float(x) for x in v]
                if not all(map(math.isfinite, row)):
                    raise ValueError("a level that is not a finite number")
                t = _finite(rec["t"], "frame time", -fmt.MAX_SECONDS, fmt.MAX_SECONDS)
                rows.append(row)
                times.append(t)
                counted_frames += 1
            elif kind == "event":
                t = _finite(rec["t"], "event time", -fmt.MAX_SECONDS, fmt.MAX_SECONDS)
                events.append(TakeEvent(int(rec["i"]), t, fmt.event_from(rec)))
                counted_events += 1
            elif kind == "gap":
                gaps.append(rec)
                counted_frames += int(rec.get("frames", 0))
                counted_events += int(rec.get("events", 0))
            elif kind == "mark":
                if (rec["frames"], rec["events"]) != (counted_frames, counted_events):
                    problems.append(f"line {n}: {rec['frames'] - counted_frames} frames and "
                                    f"{rec['events'] - counted_events} events missing before this mark")
                    counted_frames, counted_events = rec["frames"], rec["events"]
            elif kind == "end":
                end = rec
        except (ValueError, KeyError, TypeError, UnicodeDecodeError, OverflowError) as exc:
            problems.append(f"line {n}: damaged record skipped ({exc})")
    if torn.strip():
        problems.append(f"line {len(lines) + 1}: cut short (the recorder stopped mid-write); dropped")
    complete = end is not None and (end.get("frames"), end.get("events")) == (counted_frames, counted_events)
    if end is None:
        problems.append("no end record: the recorder did not close the take (crash or kill); "
                        f"loaded up to {times[-1] if times else 0:.2f} s")
    if times and max(times) - min(times) > fmt.MAX_SECONDS:
        raise UserError(f"{path}: frames span {max(times) - min(times):.0f} s, more than a take may "
                        f"({fmt.MAX_SECONDS:.0f} s, a day)")
    values = np.array(rows, dtype=np.float64).reshape(len(rows), width)
    order = np.argsort(np.array(times), kind="stable")
    if np.any(np.diff(times) < 0):
        problems.append("frame times out of order; sorted")
        values = values[order]
    return Take(header, list(header["targets"]), np.sort(np.array(times, dtype=np.float64), kind="stable"),
                values, events, gaps, complete and not any("damaged" in p for p in problems), problems, path)
