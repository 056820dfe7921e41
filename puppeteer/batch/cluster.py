"""The cluster engine: the same jobs on a dask.distributed cluster (``--engine dask --scheduler``).

dask.distributed rather than Ray: it is pure Python (a few MB of wheels, nothing to compile,
every Python the project supports), a cluster is two commands anyone can type
(``dask scheduler`` and ``dask worker ADDR --nthreads 1``) and ``LocalCluster`` gives the tests
a real two-process cluster in about a second; the batch needs nothing of Ray's object store or
actors: a job is a few hundred bytes in and a row (or a PNG) out. The scheduler already
reschedules a task whose worker died (``distributed.scheduler.allowed-failures``) and reports
``KilledWorker`` when it keeps dying, and ``retries=1`` runs a task that raised once more.

Workers keep their rigs and GL contexts between tasks (``frame.py`` caches them per thread);
start them with ``--nthreads 1`` so each uses one core, as the process pool does.

The scheduler unpickles every task it is sent (dask 2024 and later), so it needs puppeteer
installed as much as the workers do; without it every job failed with dask's "Error during
deserialization of the task graph". ``check_environment`` asks the scheduler and each worker
first, with a probe that is pickled by value (it imports nothing of puppeteer to arrive), and
refuses the run in one line naming the machines that lack it.
"""

from __future__ import annotations

import socket
from collections.abc import Callable, Generator

from puppeteer.batch import job as jobs
from puppeteer.batch.job import Job, Outcome
from puppeteer.batch.pool import describe
from puppeteer.errors import UserError

CONNECT_TIMEOUT = 10.0         # seconds
HINT = "start one with `dask scheduler` and workers with `dask worker ADDR --nthreads 1`"


def _probe(address: str) -> None:
    """Fail at once for a TCP address nothing listens on (dask itself retries until its timeout)."""
    rest = address.removeprefix("tcp://")
    host, sep, port = rest.rpartition(":")
    if "://" in rest or not sep or not port.isdigit():
        return                              # tls://, inproc://...: left to dask
    try:
        socket.create_connection((host.strip("[]") or "127.0.0.1", int(port)), timeout=CONNECT_TIMEOUT).close()
    except OSError as exc:
        raise UserError(f"cannot reach the dask scheduler at {address!r} ({exc.strerror or exc}); {HINT}") from None


def connect(address: str):
    """A dask Client for the scheduler at ``address``; UserError naming it when unreachable."""
    try:
        from distributed import Client
    except ImportError:
        raise UserError("--engine dask needs dask.distributed (pip install distributed)") from None
    _probe(address)
    try:
        return Client(address, timeout=f"{CONNECT_TIMEOUT}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise UserError(f"cannot reach the dask scheduler at {address!r} ({describe(exc)}); {HINT}") from None


def _probe_puppeteer():
    """A function that says whether puppeteer imports where it runs. It is defined inside a
    function so that cloudpickle sends its code (by value), not a reference to this module,
    which a machine without puppeteer could not resolve."""
    def importable() -> bool:
        try:
            import puppeteer.batch.job  # noqa: F401 - the job a task runs
        except ImportError:
            return False
        return True
    return importable


def check_environment(client, address: str) -> None:
    """UserError (one line) unless the scheduler and every worker can import puppeteer."""
    probe = _probe_puppeteer()
    missing = [] if client.run_on_scheduler(probe) else [f"the scheduler {address}"]
    missing += [f"worker {w}" for w, ok in sorted(client.run(probe).items()) if not ok]
    if missing:
        raise UserError(f"puppeteer is not installed on {', '.join(missing)}: the scheduler unpickles every "
                        f"job and the workers run it, so install puppeteer (this version) on every machine "
                        f"of the cluster")


def run_dask(todo: list[Job], address: str, work: Callable[[Job], jobs.Done] = jobs.run) -> Generator[Outcome, None, None]:
    """Run every job on the cluster at ``address``; one Outcome per job, in completion order."""
    from distributed import as_completed
    client = connect(address)
    try:
        check_environment(client, address)
        futures = client.map(work, todo, pure=False, retries=1)
        owner = {f.key: j for f, j in zip(futures, todo)}
        for future in as_completed(futures):
            job = owner[future.key]
            try:
                yield Outcome(job, future.result())
            except Exception as exc:  # noqa: BLE001 - KilledWorker, or the item's own failure twice: reported
                yield Outcome(job, error=describe(exc))
            future.release()
    finally:
        client.close()
