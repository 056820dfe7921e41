"""One batch run: plan the items, skip what is done, hand the rest to an engine, gather the table.

The progress bar is tqdm's (rate and time left, on stderr, silent when asked); the summary says
how many images were written, were already there, failed (each with its reason) and how fast
the run went. The run's result says whether every item of the plan is now in the folder.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Generator
from dataclasses import dataclass, field
from pathlib import Path

from puppeteer.batch import job as jobs
from puppeteer.batch import table
from puppeteer.batch.design import Item, expand
from puppeteer.batch.job import Job, Outcome
from puppeteer.batch.pool import default_workers, run_inline, run_pool
from puppeteer.batch.spec import BatchSpec, read_spec
from puppeteer.batch.store import Store, write_atomic
from puppeteer.errors import UserError

ENGINES = ("process", "dask")


@dataclass
class Summary:
    planned: int = 0
    already: int = 0
    written: int = 0
    failed: list[tuple[str, str]] = field(default_factory=list)
    retried: list[str] = field(default_factory=list)
    seconds: float = 0.0
    interrupted: bool = False
    skipped: int = 0
    repeated: int = 0
    videos: int = 0

    @property
    def complete(self) -> bool:
        return not self.failed and not self.interrupted and self.already + self.written == self.planned

    def lines(self, out: Path) -> list[str]:
        rate = self.written / self.seconds if self.seconds > 0 else 0.0
        head = (f"{self.written} images written in {self.seconds:.1f} s ({rate:.2f} images/s), "
                f"{self.already} already there, {len(self.failed)} failed, of {self.planned} planned")
        notes = [head]
        if self.skipped or self.repeated:
            notes.append(f"left out: {self.skipped} by [[skip]] rules, {self.repeated} repeated draws")
        notes += [f"retried after its worker died: {i}" for i in self.retried]
        notes += [f"failed: {i}: {why}" for i, why in self.failed]
        if self.interrupted:
            notes.append(f"interrupted: run the same command again to finish ({out} keeps what is done)")
        elif self.complete:
            notes.append(f"metadata: {out / 'metadata.parquet'} and {out / 'metadata.csv'}")
            if self.videos:
                notes.append(f"{self.videos} clip videos written to {out / 'videos'}")
        return notes


def limited(items: tuple[Item, ...], limit: int | None) -> list[Item]:
    """The first ``limit`` items of the plan (a clip's frames count as one item)."""
    if limit is None:
        return list(items)
    keep: list[Item] = []
    bases: list[str] = []
    for item in items:
        base = item.id.split("-")[0]
        if not bases or bases[-1] != base:
            if len(bases) == limit:
                break
            bases.append(base)
        keep.append(item)
    return keep


def face_paths(spec: BatchSpec, items: list[Item]) -> dict[str, str | None]:
    """Each ``face`` value of the items as a checked rig folder (None: the built-in head)."""
    from puppeteer.face.anymesh.rigdir import load_rigdir
    out: dict[str, str | None] = {}
    for face in {i.factors["face"] for i in items}:
        if face == "default":
            out[face] = None
            continue
        path = (spec.base / face).resolve()
        try:
            load_rigdir(path)
        except UserError as exc:
            raise UserError(f"{spec.path}: face {face!r}: {exc}") from None
        out[face] = str(path)
    return out


def run_batch(spec_path: Path | str, out: Path | str, limit: int | None = None, engine: str = "process",
              workers: int | None = None, scheduler: str | None = None, gather: bool = False,
              progress: bool = True, work: Callable[[Job], jobs.Done] = jobs.run, stream=None) -> Summary:
    """Render the spec's items into ``out`` and write its metadata table when every item is there.

    ``engine`` "process" runs ``workers`` processes here (default: one per core; 0: this process
    itself); "dask" sends
    the jobs to the scheduler at ``scheduler``, whose workers write into ``out`` (a shared folder)
    or, with ``gather``, return the images for this process to write. ``work`` is what a worker
    does with a job (``job.run``).
    """
    stream = stream or sys.stderr
    if engine not in ENGINES:
        raise UserError(f"unknown --engine {engine!r}; valid: {', '.join(ENGINES)}")
    if engine == "dask" and not scheduler:
        raise UserError("--engine dask needs --scheduler ADDR (e.g. tcp://10.0.0.5:8786)")
    if engine == "process" and (scheduler or gather):
        raise UserError("--scheduler and --gather are for --engine dask")
    if workers is not None and workers < 0:
        raise UserError(f"--workers {workers}: give 1 or more (0: render in this process)")
    spec = read_spec(spec_path)
    plan = expand(spec)
    items = limited(plan.items, limit)
    faces = face_paths(spec, items)
    store = Store(out)
    store.prepare()
    _writing(store.out / "spec.toml", lambda: write_atomic(store.out / "spec.toml", Path(spec_path).read_bytes()))
    done = store.done()
    summary = Summary(planned=len(items), skipped=plan.skipped, repeated=plan.repeated)
    summary.already = sum(1 for i in items if i.id in done)
    todo = [Job(i, faces[i.factors["face"]], None if gather else str(store.out)) for i in items if i.id not in done]
    start = time.perf_counter()
    if todo:
        _execute(todo, engine, workers, scheduler, work, store, summary, progress, stream)
    summary.seconds = time.perf_counter() - start
    if summary.complete:
        _writing(store.out / "metadata.parquet", lambda: table.write([store.row(i.id) for i in items], store.out))
        clip = spec.clip
        if clip is not None and clip.video:
            from puppeteer.batch.clips import write_videos
            summary.videos = _writing(store.out / "videos", lambda: write_videos(items, store, clip.fps))
    return summary


def _writing(path: Path, write: Callable):
    """``write()``, with a full disk or a read-only folder as one line naming ``path``."""
    try:
        return write()
    except OSError as exc:
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None


def _execute(todo, engine, workers, scheduler, work, store, summary, progress, stream) -> None:
    from tqdm import tqdm
    outcomes: Generator[Outcome, None, None]
    if engine == "process" and workers == 0:
        outcomes = run_inline(todo, work)
    elif engine == "process":
        outcomes = run_pool(todo, min(workers or default_workers(), len(todo)), work)
    else:
        from puppeteer.batch.cluster import run_dask
        outcomes = run_dask(todo, scheduler, work)
    bar = tqdm(total=summary.planned, initial=summary.already, unit="img", file=stream,
               disable=not progress, dynamic_ncols=True, smoothing=0.1)
    try:
        for outcome in outcomes:
            if outcome.retried:
                summary.retried.append(outcome.job.item.id)
            done = outcome.done
            if outcome.error is not None or done is None:
                summary.failed.append((outcome.job.item.id, outcome.error or "no result"))
                continue
            if done.png is not None:
                try:
                    store.write_item(done.id, done.png, done.row)
                except OSError as exc:
                    summary.failed.append((outcome.job.item.id, f"cannot write it: {exc.strerror or exc}"))
                    continue
            summary.written += 1
            bar.update(1)
    except KeyboardInterrupt:
        summary.interrupted = True
        outcomes.close()
    finally:
        bar.close()
