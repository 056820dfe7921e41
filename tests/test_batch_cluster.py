"""The dask engine on a real local cluster of two worker processes started here: item by item the
same pictures and rows as the process pool, with the workers writing into the shared folder
and with ``--gather`` (the images sent back to the client)."""

from __future__ import annotations

import distributed
import pytest

from puppeteer.batch.run import run_batch
from puppeteer.errors import UserError
from tests.batch_support import tiny_spec
from tests.test_batch_pool import same_run


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as local:
        yield local


def test_the_cluster_makes_what_the_process_pool_makes(tmp_path, cluster):
    spec = tiny_spec(tmp_path, step=0.25)                         # 10 items
    pool = run_batch(spec, tmp_path / "pool", workers=1, progress=False)    # one rig to build, not two
    shared = run_batch(spec, tmp_path / "dask", engine="dask", scheduler=cluster.scheduler_address,
                       progress=False)
    gathered = run_batch(spec, tmp_path / "gather", engine="dask", scheduler=cluster.scheduler_address,
                         gather=True, progress=False)
    assert pool.complete and shared.complete and gathered.complete
    assert pool.written == shared.written == gathered.written == 10
    same_run(tmp_path / "pool", tmp_path / "dask")
    same_run(tmp_path / "pool", tmp_path / "gather")


def test_an_unreachable_scheduler_is_one_line(tmp_path):
    spec = tiny_spec(tmp_path)
    with pytest.raises(UserError, match="cannot reach the dask scheduler at 'tcp://127.0.0.1:9'"):
        run_batch(spec, tmp_path / "out", engine="dask", scheduler="tcp://127.0.0.1:9", progress=False)
