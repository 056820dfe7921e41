"""The dask engine on a real local cluster of two worker processes started here: item by item the
same pictures and rows as a run in this process, with the workers writing into the shared folder
and with ``--gather`` (the images sent back to the client). The process pool makes what this
process makes (test_batch_pool), so the cluster makes what the pool makes."""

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


def test_the_cluster_makes_what_this_process_makes(tmp_path, cluster):
    spec = tiny_spec(tmp_path, step=0.25)                         # 10 items
    here = run_batch(spec, tmp_path / "here", workers=0, progress=False)    # this process's rig, already built
    shared = run_batch(spec, tmp_path / "dask", engine="dask", scheduler=cluster.scheduler_address,
                       progress=False)
    gathered = run_batch(spec, tmp_path / "gather", engine="dask", scheduler=cluster.scheduler_address,
                         gather=True, progress=False)
    assert here.complete and shared.complete and gathered.complete
    assert here.written == shared.written == gathered.written == 10
    same_run(tmp_path / "here", tmp_path / "dask")
    same_run(tmp_path / "here", tmp_path / "gather")


def test_an_unreachable_scheduler_is_one_line(tmp_path):
    spec = tiny_spec(tmp_path)
    with pytest.raises(UserError, match="cannot reach the dask scheduler at 'tcp://127.0.0.1:9'"):
        run_batch(spec, tmp_path / "out", engine="dask", scheduler="tcp://127.0.0.1:9", progress=False)


HIDDEN_SCHEDULER = """\
import sys
sys.modules["puppeteer"] = None          # a scheduler machine without puppeteer installed
sys.argv = ["dask-scheduler", "--host", "127.0.0.1", "--port", sys.argv[1], "--no-dashboard"]
from distributed.cli.dask_scheduler import main
main()
"""


def test_a_scheduler_without_puppeteer_is_one_line_before_any_job(tmp_path):
    import socket
    import subprocess
    import sys
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    scheduler = subprocess.Popen([sys.executable, "-c", HIDDEN_SCHEDULER, str(port)], cwd=tmp_path,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        for line in scheduler.stderr:                   # dask logs its address once it listens
            if "Scheduler at:" in line:
                break
        address = f"tcp://127.0.0.1:{port}"
        with pytest.raises(UserError) as info:
            run_batch(tiny_spec(tmp_path), tmp_path / "out", engine="dask", scheduler=address, progress=False)
        message = str(info.value)
        assert message.startswith(f"puppeteer is not installed on the scheduler {address}:") and "\n" not in message
        assert not list((tmp_path / "out" / "images").iterdir())
    finally:
        scheduler.terminate()
        scheduler.wait(timeout=30)
