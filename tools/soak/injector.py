"""The fault schedule run on a thread of its own while the show plays, and each fault judged.

``run_faults`` injects the faults of a plan one at a time (the next waits for the previous to
recover), undoes each after its hold and waits for control to come back; ``judge`` then reads
what the overlay showed and how the frames went during each one. Nothing here runs on the
render thread.
"""

from __future__ import annotations

import logging
import re
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from tools.soak import faults as fault_kinds
from tools.soak.watch import MessageLog

if TYPE_CHECKING:                       # run.py builds the context and imports this module
    from puppeteer.soak.run import SoakContext

log = logging.getLogger(__name__)


@dataclass
class FaultRecord:
    name: str
    device: str
    start: float                        # seconds from the run's start
    restored: float
    recovered: float | None             # None: control did not come back in time
    frames: int = 0                     # frames drawn from the injection to the recovery
    max_frame_ms: float = 0.0
    expected: list[str] = field(default_factory=list)
    missing: list[str] = field(default_factory=list)
    messages: list[str] = field(default_factory=list)
    on_disk: int = -1                   # a full disk: bytes of the take file while it was full
    detail: str = ""

    @property
    def ok(self) -> bool:
        return self.recovered is not None and not self.missing and self.frames > 0


def run_faults(ctx: SoakContext, plan, t0: float, t_end: float, out: list[FaultRecord]) -> None:
    for at, fault in plan:
        start = max(t0 + at, time.monotonic())
        if ctx.stopping.wait(max(0.0, start - time.monotonic())):
            return
        if time.monotonic() + fault.hold + fault_kinds.RECOVERY / 2 > t_end:
            return                        # not enough run left to see it through
        injected = time.monotonic()
        expected = fault.expect(ctx)
        try:
            fault.inject(ctx)
            if ctx.stopping.wait(fault.hold):
                fault.restore(ctx)
                return
            ctx.mark_restore()
            fault.restore(ctx)
        except Exception:                 # a fault that cannot be injected is a soak bug: report it
            log.exception("fault %s failed", fault.name)
            out.append(FaultRecord(fault.name, fault.device, injected - t0, time.monotonic() - t0, None,
                                   expected=expected, missing=["(the fault could not be injected)"]))
            continue
        restored = time.monotonic()
        recovered = None
        while time.monotonic() - restored < fault_kinds.RECOVERY:
            if fault.recovered(ctx):
                recovered = time.monotonic()
                break
            if ctx.stopping.wait(0.02):
                break
        out.append(FaultRecord(fault.name, fault.device, injected - t0, restored - t0,
                               None if recovered is None else recovered - t0, expected=expected,
                               on_disk=getattr(fault, "on_disk", -1)))


def judge(records: list[FaultRecord], messages: MessageLog, swaps: np.ndarray, t0: float) -> None:
    for rec in records:
        start = t0 + rec.start
        end = t0 + (rec.recovered if rec.recovered is not None else rec.restored + fault_kinds.RECOVERY)
        rec.messages = messages.between(start, end + 0.5)
        rec.missing = rec.missing or [p for p in rec.expected if not any(re.search(p, m) for m in rec.messages)]
        inside = np.flatnonzero((swaps >= start) & (swaps <= end))
        rec.frames = int(len(inside))
        if len(inside):
            lo = max(1, inside[0])
            gaps = np.diff(swaps[lo - 1:inside[-1] + 1])
            rec.max_frame_ms = float(gaps.max() * 1000.0) if len(gaps) else 0.0


def during(records: list[FaultRecord], t: float) -> str:
    for rec in records:
        end = rec.recovered if rec.recovered is not None else rec.restored + fault_kinds.RECOVERY
        if rec.start <= t <= end:
            return rec.name
    return ""
