"""A soak's result judged against the targets, as text, JSON and the docs/reliability.md table.

Targets (issue 10): no frame over 50 ms after the warm-up; memory growth under 5 MB from the
end of the warm-up to the end; every event accounted for (each device's ledger balances); the
take loads complete, with every frame drawn and every event drained while it recorded; and,
for the fault injection, every planned fault run with frames drawn through it, the overlay
saying what happened and control coming back. Closing must leave no thread and no open file
of the app behind, within a second.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MAX_FRAME_MS = 50.0
MAX_GROWTH = 5 * 1024 * 1024
MAX_CLOSE_S = 1.0
BEGIN, END = "<!-- soak:begin -->", "<!-- soak:end -->"


@dataclass(frozen=True)
class Target:
    name: str
    value: str
    goal: str
    ok: bool


def _pct(a: np.ndarray, q: float) -> float:
    return float(np.percentile(a, q)) if len(a) else 0.0


def targets(result) -> list[Target]:
    ft = result.frame_ms
    growth = result.rss_end - result.rss_start
    take = result.take
    out = [
        Target("max frame time after warm-up", f"{ft.max() if len(ft) else 0:.1f} ms", f"<= {MAX_FRAME_MS:g} ms",
               bool(len(ft)) and float(ft.max()) <= MAX_FRAME_MS),
        Target("memory growth", f"{growth / 1048576:+.2f} MB", "< 5 MB", growth < MAX_GROWTH),
        Target("every event accounted for", ", ".join(f"{ledger.label} {'ok' if ledger.balanced else 'NO'}" for ledger in result.ledgers),
               "all ledgers balance", bool(result.ledgers) and all(ledger.balanced for ledger in result.ledgers)),
        Target("take loads complete",
               f"{take.get('frames', 0)}/{take.get('frames_drawn', 0)} frames, "
               f"{take.get('events', 0)}/{take.get('events_drained', 0)} events",
               "complete, all frames and events",
               bool(take.get("loaded") and take.get("complete") and take["frames"] == take["frames_drawn"]
                    and take["events"] == take["events_drained"])),
    ]
    if result.options.faults:
        ok = [f for f in result.faults if f.ok]
        out.append(Target("faults survived", f"{len(ok)}/{result.faults_planned}",
                          "all: drawn through, told on screen, control back",
                          result.faults_planned > 0 and len(ok) == result.faults_planned))
    out.append(Target("closed on exit", f"{result.close_s:.2f} s, {len(result.threads_left)} threads, "
                      f"{result.fds_after - result.fds_before:+d} fds", "< 1 s, 0 threads, +0 fds",
                      result.close_s < MAX_CLOSE_S and not result.threads_left
                      and result.fds_after <= result.fds_before))
    return out


def passed(result) -> bool:
    return all(t.ok for t in targets(result))


TAIL_MS = (33, 40, 50)      # the tail counted: over one and a half frames at 45 fps, 40 ms, the target


def _worst(result) -> list[str]:
    """Each worst frame: its time, the fault it fell in, its phases and the host's steal."""
    steal = list(result.worst_steal) + [None] * (len(result.worst) - len(result.worst_steal))
    threads = list(result.worst_threads) + [None] * (len(result.worst) - len(result.worst_threads))
    paused = list(result.worst_paused) + [0.0] * (len(result.worst) - len(result.worst_paused))
    out = []
    for (ms, at, what, phases), st, busy, pause in zip(result.worst, steal, threads, paused):
        text = f"{ms:.1f} ms at {at:.1f} s" + (f" during {what}" if what else "")
        text += " (" + ", ".join(f"{k} {v:.0f}" for k, v in phases.items())
        if st is not None:
            text += f"; host steal {st[0] * 1000:.0f} ms in it, {st[1] * 1000:.0f} ms in its second"
        if pause:
            text += f"; the machine paused {pause * 1000:.0f} ms in it"
        if busy:
            text += "; CPU in it " + ", ".join(f"{name} {s * 1000:.0f} ms" for name, s in busy)
        out.append(text + ")")
    return out


HOST_STEAL_S = 0.02     # two clock ticks of steal inside a frame: the host had the CPUs
HOST_PAUSE_S = 0.010    # the machine stopped for 10 ms inside a frame


def host_caused(frame) -> bool:
    """A frame over 50 ms (ms, s stolen, at s, s paused) that fell where the host took the
    machine away: two clock ticks of steal in it, or the whole machine paused 10 ms in it."""
    stolen, paused = frame[1], (frame[3] if len(frame) > 3 else 0.0)
    return stolen >= HOST_STEAL_S or paused >= HOST_PAUSE_S


def machine_pauses(result) -> str:
    p = [ms for _, ms in result.pauses]
    head = f"machine pauses (a watcher process, {result.pause_watcher}, woke over 5 ms late), after the warm-up: "
    if not p:
        return head + "none"
    long = [f"{at:.1f} s ({ms:.0f} ms)" for at, ms in result.pauses if ms > 20.0]
    return (head + f"{len(p)}, {sum(p):.0f} ms in all, longest {max(p):.0f} ms"
            + ("; over 20 ms at " + ", ".join(long) if long else ""))


def frames_over_50(result) -> str:
    host = [f for f in result.over_50 if host_caused(f)]
    return (f"frames over 50 ms: {len(result.over_50)}, of which {len(host)} with the host's steal (>= 20 ms) "
            f"or a machine pause (>= 10 ms) inside them and {len(result.over_50) - len(host)} without")


def lines(result) -> list[str]:
    o = result.options
    ft = result.frame_ms
    out = [f"soak: {o.duration:g} s offscreen at {o.size[0]}x{o.size[1]}, MSAA {o.msaa}, paced to {o.fps:g} fps; "
           f"take disk: {result.disk_kind}; scheduling {result.scheduling}, nice {result.nice}; {result.machine}; load average at the end "
           f"{result.load[0]:.2f} {result.load[1]:.2f} {result.load[2]:.2f}; CPU {result.cpu_s / max(result.wall, 1e-9):.2f} cores",
           f"frames: {result.frames} in {result.wall:.1f} s; after the {o.warmup:g} s warm-up {len(ft)} frames: "
           f"median {_pct(ft, 50):.1f} ms, p99 {_pct(ft, 99):.1f} ms, max {ft.max() if len(ft) else 0:.1f} ms; "
           + ", ".join(f"{int((ft > ms).sum())} over {ms} ms" for ms in TAIL_MS),
           "median per frame: " + ", ".join(f"{k} {v:.1f} ms" for k, v in result.phases_ms.items()),
           "worst frames: " + "; ".join(_worst(result)),
           f"host steal (CPU time the hypervisor gave to other guests, all CPUs, after the warm-up): "
           f"{result.steal_s:.2f} s in {result.wall - o.warmup:.0f} s",
           machine_pauses(result),
           frames_over_50(result),
           "CPU by thread: " + ", ".join(f"{k} {v:.1f} s" for k, v in sorted(result.threads_cpu.items(),
                                                                             key=lambda kv: -kv[1]) if v >= 0.05),
           f"garbage collector: {result.gc_ms[0]} collections, {result.gc_ms[1]:.0f} ms in all, longest "
           f"{result.gc_ms[2]:.1f} ms",
           f"memory (RSS): {result.rss_start / 1048576:.1f} MB after warm-up, {result.rss_end / 1048576:.1f} MB "
           f"at the end ({(result.rss_end - result.rss_start) / 1048576:+.2f} MB: "
           f"{((result.rss_end - result.shared_end) - (result.rss_start - result.shared_start)) / 1048576:+.2f} MB "
           f"anonymous, {(result.shared_end - result.shared_start) / 1048576:+.2f} MB file-backed); every 10 s: "
           + " ".join(f"{rss / 1048576:.1f}" for _, rss in result.rss_curve)]
    for ledger in result.ledgers:
        out.append(f"{ledger.label}: {ledger.sent} {ledger.unit} sent (lost on the wire: {_counts(ledger.wire_lost) or 'none'}), {ledger.received} "
                   f"read ({_counts(ledger.outcomes)}); junk: {_counts(ledger.junk) or 'none'}")
        out.append(f"{ledger.label}: {ledger.emitted} events in, {ledger.applied} applied, dropped: {_counts(ledger.dropped) or 'none'}"
                   f" -> {'balanced' if ledger.balanced else 'NOT BALANCED: ' + '; '.join(ledger.failures())}")
    take = result.take
    if take.get("loaded"):
        out.append(f"take: {take['frames']} frames (drawn while recording: {take['frames_drawn']}), {take['events']} "
                   f"events (drained: {take['events_drained']}), gaps {take['gap_frames']} frames / "
                   f"{take['gap_events']} events, {'complete' if take['complete'] else 'INCOMPLETE'}, "
                   f"{take['bytes'] / 1048576:.1f} MB" + (f"; problems: {'; '.join(take['problems'])}" if take['problems'] else ""))
    else:
        out.append(f"take: did not load: {take.get('problem')}")
    if result.options.faults:
        out.append(f"faults: {len(result.faults)} run of {result.faults_planned} planned")
        for f in result.faults:
            back = f"control back after {f.recovered - f.restored:.2f} s" if f.recovered is not None else "CONTROL NOT BACK"
            state = "ok" if f.ok else "FAILED" + (f" (missing messages: {', '.join(f.missing)})" if f.missing else "")
            out.append(f"  {f.start:6.1f} s {f.name}: {f.frames} frames drawn (max {f.max_frame_ms:.1f} ms), {back}; {state}")
            for m in _unique(f.messages)[:4]:
                out.append(f"           overlay: {m}")
            if f.detail:
                out.append(f"           {f.detail}")
    out.append(f"close: {result.close_s:.2f} s (devices {result.close_parts[0]:.2f} s, the rest "
               f"{result.close_parts[1]:.2f} s); threads left: {', '.join(result.threads_left) or 'none'}; "
               f"open files {result.fds_before} before, {result.fds_after} after")
    out.append("targets: " + "; ".join(f"{t.name} {t.value} ({t.goal}) {'met' if t.ok else 'MISSED'}"
                                       for t in targets(result)))
    return out


def _counts(counter) -> str:
    return ", ".join(f"{k} {v}" for k, v in counter.items() if v)


def _unique(items: list[str]) -> list[str]:
    seen, out = set(), []
    for m in items:
        key = re.sub(r"\d+", "#", m)
        if key not in seen:
            seen.add(key)
            out.append(m)
    return out


def as_json(result) -> dict:
    ft = result.frame_ms
    return {"options": {k: (list(v) if isinstance(v, tuple) else (str(v) if isinstance(v, Path) else v))
                        for k, v in vars(result.options).items()},
            "frames": result.frames, "wall_s": result.wall,
            "frame_ms": {"count": len(ft), "median": _pct(ft, 50), "p99": _pct(ft, 99),
                         "max": float(ft.max()) if len(ft) else 0.0,
                         "over": {str(ms): int((ft > ms).sum()) for ms in TAIL_MS}},
            "worst": result.worst, "worst_steal_s": result.worst_steal,
            "worst_threads_s": result.worst_threads, "over_50": result.over_50, "steal_s": result.steal_s,
            "t0_monotonic": result.t0_monotonic, "pauses": result.pauses, "pause_watcher": result.pause_watcher,
            "worst_paused_s": result.worst_paused,
            "rss_start": result.rss_start, "rss_end": result.rss_end,
            "shared_start": result.shared_start, "shared_end": result.shared_end,
            "ledgers": [ledger.as_dict() for ledger in result.ledgers],
            "faults": [{**vars(f), "ok": f.ok} for f in result.faults], "faults_planned": result.faults_planned,
            "take": result.take, "close_s": result.close_s, "threads_left": result.threads_left,
            "fds_before": result.fds_before, "fds_after": result.fds_after, "disk": result.disk_kind,
            "load": list(result.load), "cpu_s": result.cpu_s,
            "targets": [vars(t) for t in targets(result)], "passed": passed(result)}


def markdown_table(result) -> str:
    rows = ["| target | measured | goal | |", "|---|---|---|---|"]
    rows += [f"| {t.name} | {t.value} | {t.goal} | {'met' if t.ok else '**missed**'} |" for t in targets(result)]
    ft = result.frame_ms
    rows += ["", "| device | sent | read | events in | applied | dropped (reason) | balanced |", "|---|---|---|---|---|---|---|"]
    rows += [f"| {ledger.label} | {ledger.sent} {ledger.unit} | {ledger.received} | {ledger.emitted} | {ledger.applied} | "
             f"{_counts(ledger.dropped) or 'none'} | {'yes' if ledger.balanced else '**no**'} |" for ledger in result.ledgers]
    rows += ["", f"Frames {result.frames}; after warm-up median {_pct(ft, 50):.1f} ms, p99 {_pct(ft, 99):.1f} ms, "
                 f"max {ft.max() if len(ft) else 0:.1f} ms."]
    return "\n".join(rows)


def write_docs(result, path: Path, command: str) -> None:
    """Replace the generated part of ``path`` (between the soak markers) with this run."""
    generated = "\n".join([BEGIN, f"Generated by `{command}`.", "", markdown_table(result), "",
                           "Full output:", "", "```", *lines(result), "```", END])
    text = path.read_text(encoding="utf-8") if path.exists() else f"# Reliability\n\n{BEGIN}\n{END}\n"
    if BEGIN not in text:
        text = text.rstrip() + f"\n\n{BEGIN}\n{END}\n"
    head, _, rest = text.partition(BEGIN)
    _, _, tail = rest.partition(END)
    path.write_text(head + generated + tail, encoding="utf-8")


def dump_json(result, path: Path) -> None:
    path.write_text(json.dumps(as_json(result), indent=1, default=float), encoding="utf-8")
