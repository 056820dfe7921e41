"""What a worker does with one item, whichever engine sent it: render, describe, write.

A job is plain data (an ``Item`` and where things go) so it pickles for a process pool and for
dask. With ``out`` set the worker writes the image and its row into the shared output folder and
returns the row; with ``out`` None (a cluster whose workers do not see the client's folder) it
returns the PNG bytes too and the client writes them.
"""

from __future__ import annotations

from dataclasses import dataclass

from puppeteer.batch import table
from puppeteer.batch.design import Item
from puppeteer.batch.frame import render_item
from puppeteer.batch.store import Store, png_bytes


@dataclass(frozen=True)
class Job:
    item: Item
    face_path: str | None = None        # the item's face resolved to a folder (None: built-in head)
    out: str | None = None              # the shared output folder, or None to return the bytes


@dataclass(frozen=True)
class Done:
    id: str
    row: dict
    png: bytes | None = None


def run(job: Job) -> Done:
    """Render ``job``'s item and write it (or return it); exceptions are the engine's to report."""
    rendered = render_item(job.item.factors, job.item.ramp, job.face_path)
    row = table.row(job.item, rendered)
    png = png_bytes(rendered.image)
    if job.out is None:
        return Done(job.item.id, row, png)
    Store(job.out).write_item(job.item.id, png, row)
    return Done(job.item.id, row)


@dataclass(frozen=True)
class Outcome:
    """What an engine reports for a job: its ``done`` result, or the ``error`` that stopped it
    (after the retry); ``retried`` when a worker died under it once."""

    job: Job
    done: Done | None = None
    error: str | None = None
    retried: bool = False
