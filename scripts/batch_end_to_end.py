"""A large batch end to end: the process pool interrupted halfway and run again, then a local
dask cluster, and the two folders compared item by item (every row and every pixel).

    python scripts/batch_end_to_end.py [--samples 2000] [--workers 2] [--keep DIR]

The spec is ``examples/batch/random_aus.toml`` with ``samples`` items and a ``background``
factor drawn from studio and transparent (so RGBA pictures and the ARKit columns are in the
comparison). Each step runs ``puppeteer batch`` as a command in its own process group, as a user
would: the first pool run gets Ctrl-C (SIGINT to the group) once half the rows are written, the
rerun must find those and write the rest, and the cluster (``dask scheduler`` and one
``dask worker --nworkers W --nthreads 1`` on 127.0.0.1) must make the same folder. Prints the
times, the images per second and the load average of each step; exits 1 on any difference.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from puppeteer.batch import table  # noqa: E402
from puppeteer.batch.design import expand  # noqa: E402
from puppeteer.batch.pool import worker_environment  # noqa: E402
from puppeteer.batch.spec import read_spec  # noqa: E402

PYTHON = sys.executable
DASK = str(Path(sys.executable).with_name("dask"))


def spec_text(samples: int) -> str:
    text = (ROOT / "examples" / "batch" / "random_aus.toml").read_text()
    text = re.sub(r"(?m)^samples = \d+$", f"samples = {samples}", text)
    return text + 'background = ["studio", "transparent"]\n'


def batch(spec: Path, out: Path, *options: str) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen([PYTHON, "-m", "puppeteer", "batch", str(spec), "--out", str(out), "--no-progress",
                             *options], cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)


def rows_written(out: Path) -> int:
    folder = out / "rows"
    return sum(1 for _ in folder.glob("*.json")) if folder.exists() else 0


def step(name: str, start: float, images: int, extra: str = "") -> None:
    seconds = time.perf_counter() - start
    print(f"{name}: {images} images in {seconds:.0f} s, {images / seconds:.2f} images/s, "
          f"load {os.getloadavg()[0]:.1f}{extra}", flush=True)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port: int, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1.0).close()
            return
        except OSError:
            time.sleep(0.2)
    raise SystemExit(f"the dask scheduler did not listen on {port}")


def pool_interrupted_and_rerun(spec: Path, out: Path, planned: list[str], workers: int) -> bool:
    start = time.perf_counter()
    first = batch(spec, out, "--workers", str(workers))
    while rows_written(out) < len(planned) // 2 and first.poll() is None:
        time.sleep(0.5)
    os.killpg(first.pid, signal.SIGINT)
    _, err = first.communicate()
    before = rows_written(out)
    step("pool, interrupted", start, before, f", exit {first.returncode}")
    ok = first.returncode == 130 and 0 < before < len(planned)
    start = time.perf_counter()
    second = batch(spec, out, "--workers", str(workers))
    text, err = second.communicate()
    step("pool, run again", start, len(planned) - before, f", exit {second.returncode}")
    ok = ok and second.returncode == 0 and f"{before} already there" in text.decode()
    images = sorted(p.stem for p in (out / "images").iterdir())
    stale = [p for p in out.rglob("*") if p.name.endswith(".tmp")]
    print(f"pool: {len(images)} images for {len(planned)} planned, each once: {images == sorted(planned)}; "
          f"temporaries left: {len(stale)}")
    if not ok:
        print(err.decode(), file=sys.stderr)
    return ok and images == sorted(planned) and not stale


def cluster_run(spec: Path, out: Path, workers: int) -> bool:
    port = free_port()
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "start_new_session": True}
    env = dict(os.environ, PYTHONPATH=str(ROOT))        # the scheduler unpickles the jobs: it needs puppeteer
    scheduler = subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                                  "--no-dashboard"], cwd=ROOT, env=env, **quiet)
    worker = None
    try:
        wait_for_port(port)
        env.update(worker_environment(workers))          # the pool's thread counts
        worker = subprocess.Popen([DASK, "worker", f"tcp://127.0.0.1:{port}", "--nworkers", str(workers),
                                   "--nthreads", "1", "--no-dashboard"], cwd=ROOT, env=env, **quiet)
        start = time.perf_counter()
        run = batch(spec, out, "--engine", "dask", "--scheduler", f"tcp://127.0.0.1:{port}")
        text, err = run.communicate()
        step("cluster", start, rows_written(out), f", exit {run.returncode}")
        if run.returncode:
            print(err.decode(), file=sys.stderr)
        return run.returncode == 0
    finally:
        for process in (worker, scheduler):
            if process is not None and process.poll() is None:
                os.killpg(process.pid, signal.SIGTERM)
                process.wait(timeout=60)


def same(a: Path, b: Path) -> bool:
    rows_a = {r["id"]: r for r in table.read(a / "metadata.parquet")}
    rows_b = {r["id"]: r for r in table.read(b / "metadata.parquet")}
    differ = [i for i in rows_a if rows_a[i] != rows_b.get(i, {}) and not _nan_equal(rows_a[i], rows_b.get(i))]
    pixels = []
    alpha = 0
    for item_id, row in rows_a.items():
        with Image.open(a / row["file"]) as x, Image.open(b / row["file"]) as y:
            alpha += x.mode == "RGBA"
            if x.mode != y.mode or not np.array_equal(np.asarray(x), np.asarray(y)):
                pixels.append(item_id)
    print(f"compared {len(rows_a)} items ({alpha} RGBA): rows differ {len(differ)}, pixels differ {len(pixels)}, "
          f"ids only on one side {len(set(rows_a) ^ set(rows_b))}")
    return not differ and not pixels and set(rows_a) == set(rows_b)


def _nan_equal(x: dict, y: dict | None) -> bool:
    if y is None or x.keys() != y.keys():
        return False
    return all(a == b or (a != a and b != b) for a, b in ((x[k], y[k]) for k in x))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--keep", type=Path, default=None, help="write the two folders here (default: a temp dir)")
    args = parser.parse_args()
    print(f"load average before: {os.getloadavg()}, cores: {os.cpu_count()}", flush=True)
    with tempfile.TemporaryDirectory() as scratch:
        folder = args.keep or Path(scratch)
        folder.mkdir(parents=True, exist_ok=True)
        spec = folder / "spec.toml"
        spec.write_text(spec_text(args.samples))
        planned = [i.id for i in expand(read_spec(spec)).items]
        ok = pool_interrupted_and_rerun(spec, folder / "pool", planned, args.workers)
        ok = cluster_run(spec, folder / "cluster", args.workers) and ok
        ok = same(folder / "pool", folder / "cluster") and ok
    print(f"load average after: {os.getloadavg()}; {'every item identical' if ok else 'FAILED'}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
