"""Stimulus sets at scale: ``puppeteer batch SPEC.toml --out DIR``.

A spec (``spec.py``) names factors and a design; ``design.py`` expands it into items with stable
ids; each item is rendered by ``frame.py`` (the one call site that turns an item into a picture
and its ground truth), written by ``store.py`` (atomically: a rerun skips what is done) and
described by a row of the metadata table (``table.py``). ``pool.py`` runs items on a process
pool on this machine, ``cluster.py`` on a dask.distributed cluster; ``run.py`` plans a run,
hands the items to an engine, draws the progress bar and writes the table. docs/batch.md is the
user's guide.
"""
