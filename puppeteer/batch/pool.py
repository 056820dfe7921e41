"""The one-machine engine: a pool of worker processes, each with its own EGL context and rig.

Workers are started with ``spawn`` (a fresh interpreter: no GL state or threads inherited from
the parent) and ignore Ctrl-C, so an interrupted run lets each worker finish the item it is
writing (atomically) and the one queued for it, and stops handing out new ones. ``DEPTH``
items per worker are in flight: the one it draws and the next, already in the pool's call
queue, so a worker that finishes starts its next item at once instead of waiting for this
process to hear of the result and send another (1 to 10 ms per item, more on a loaded machine,
a core idle meanwhile). When a worker dies (killed, out of memory, a crash in the driver)
exactly the items in flight are known, though not which of them killed it (the pool breaks for
all of them): each is retried once, alone, on a fresh pool, so a death there is its own; it is
reported as failed if it dies again, and the others it took down are written.
Rendering on llvmpipe is CPU-bound and single-threaded per context, so one worker per core is
the default.

Each worker gets one BLAS thread and its share of the cores for llvmpipe's rasteriser
(``worker_environment``): a worker per core is already all the parallelism there is, and
OpenBLAS's own threads fighting over the cores made the rig's one least-squares fit take 3.3 s
instead of 0.34 s per worker on this 2-core machine. Variables the user set are left alone.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections import deque
from collections.abc import Callable, Generator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, ThreadPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager

from puppeteer.batch import job as jobs
from puppeteer.batch.job import Job, Outcome

DEPTH = 2           # items in flight per worker: the one drawn and the next one, queued


def default_workers() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:                  # not on Linux
        return max(1, os.cpu_count() or 1)


def worker_environment(workers: int, cores: int | None = None) -> dict[str, str]:
    """The thread counts a pool of ``workers`` processes starts them with."""
    share = max(1, (cores or default_workers()) // max(workers, 1))
    return {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
            "LP_NUM_THREADS": str(share)}


@contextmanager
def environment(values: dict[str, str]):
    """``values`` in os.environ (where not already set) while the pool starts its workers."""
    added = {k: v for k, v in values.items() if k not in os.environ}
    os.environ.update(added)
    try:
        yield
    finally:
        for key in added:
            os.environ.pop(key, None)


def _ignore_interrupt() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def describe(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


_inline_thread: ThreadPoolExecutor | None = None


def _inline() -> ThreadPoolExecutor:
    """The one thread of this process that draws inline runs. A GL context is current per
    thread, and drawing makes the batch's own context current: on a thread of its own the
    caller's context (an app's, a test's) stays current on the caller's thread."""
    global _inline_thread
    if _inline_thread is None:
        _inline_thread = ThreadPoolExecutor(max_workers=1, thread_name_prefix="batch-inline")
    return _inline_thread


def run_inline(todo: list[Job], work: Callable[[Job], jobs.Done] = jobs.run) -> Generator[Outcome, None, None]:
    """Run every job in this process, in order (``--workers 0``: no start-up, for a quick look;
    a crash here ends the run). The jobs run one at a time on one thread kept for the process
    (``_inline``), so its context, rigs and drawers serve every inline run."""
    for job in todo:
        try:
            yield Outcome(job, _inline().submit(work, job).result())
        except Exception as exc:  # noqa: BLE001 - any failure of one item is that item's, reported
            yield Outcome(job, error=describe(exc))


def run_pool(todo: list[Job], workers: int, work: Callable[[Job], jobs.Done] = jobs.run) -> Generator[Outcome, None, None]:
    """Run every job on ``workers`` processes; one Outcome per job, in completion order."""
    context = multiprocessing.get_context("spawn")
    with environment(worker_environment(workers)):
        yield from _rounds(deque(todo), context, workers, work)


def _rounds(pending: deque, context, workers: int, work) -> Generator[Outcome, None, None]:
    """Pools one after another: a fresh one after a worker died, until nothing is pending.

    The jobs in flight when a worker died are ``suspects``: each runs again alone (nothing else
    in flight), so a worker that dies under it was killed by it, and it is reported."""
    suspects: deque = deque()
    retried: set[str] = set()
    while pending or suspects:
        pool = ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_ignore_interrupt)
        inflight: dict = {}
        alone = False
        broken = False
        try:
            while (pending or suspects or inflight) and not broken:
                if suspects and not inflight:
                    job = suspects.popleft()
                    inflight[pool.submit(work, job)] = job
                    alone = True
                while not suspects and not alone and pending and len(inflight) < workers * DEPTH:
                    job = pending.popleft()
                    inflight[pool.submit(work, job)] = job
                finished, _ = wait(inflight, return_when=FIRST_COMPLETED)
                for future in finished:
                    job = inflight.pop(future)
                    try:
                        yield Outcome(job, future.result(), retried=job.item.id in retried)
                    except BrokenProcessPool:
                        broken = True
                        inflight[future] = job          # with the others still in flight
                    except Exception as exc:  # noqa: BLE001 - the item's own failure (disk full, bad rig): reported
                        yield Outcome(job, error=describe(exc))
                alone = alone and bool(inflight)
            if broken:
                if alone:                               # it died alone: it is what kills its worker
                    (job,) = inflight.values()
                    yield Outcome(job, error="its worker process died twice", retried=True)
                else:
                    for job in inflight.values():
                        retried.add(job.item.id)
                        suspects.append(job)
        finally:
            pool.shutdown(wait=not broken, cancel_futures=True)
