"""The procedural default head (see build.py for the steps, shape.py for the surface).

``build_head(lod)`` returns the same deterministic FaceMesh every time for the same
``configs/face/head.toml``; results are cached in memory and on disk (the build casts about
twenty thousand rays, most of them candidates for the samples, each sampled some ninety times
along its length, and takes 20-30 s of CPU at level 0 on a slow 2-core host; a cached load
takes milliseconds). The cache key covers the
proportions and the code of the build, so a change to either builds afresh.
"""

from __future__ import annotations

import hashlib
import io
import os
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from puppeteer import configfile, resources
from puppeteer.face.mesh import FaceMesh

_BUILD_VERSION = "1"


def head_params(path: Path | None = None) -> dict:
    """The proportions in configs/face/head.toml, or in a copy of it at ``path``.

    Every key of the file is a number the build reads, so the shipped file is the schema of a
    copy: the same tables and keys, each value of the same kind (see configfile.conform).
    """
    shipped = resources.config_path("face", "head.toml")
    doc = configfile.read(shipped if path is None else path, "head file")
    if path is not None and Path(path) != shipped:
        configfile.conform(doc.root, configfile.read(shipped, "head file").data)
    return doc.data


def _cache_dir() -> Path:
    base = os.environ.get("PUPPETEER_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "puppeteer")
    return Path(base)


def _key(lod: int) -> str:
    src = resources.config_path("face", "head.toml").read_bytes()
    code = b"".join((Path(__file__).parent / f).read_bytes()
                    for f in ("shape.py", "ears.py", "loops.py", "rows.py", "sampling.py", "regions.py", "flips.py", "build.py"))
    code += (Path(__file__).parent.parent / "outline.py").read_bytes()
    return hashlib.sha256(src + code + _BUILD_VERSION.encode() + bytes([lod])).hexdigest()[:16]


def _save(mesh: FaceMesh, path: Path) -> None:
    arrays: dict[str, Any] = {"vertices": mesh.vertices, "triangles": mesh.triangles, "region": mesh.region,
              "tint": mesh.tint, "lod": np.array(mesh.lod)}
    arrays.update({f"sub_{k}": v for k, v in mesh.subregions.items()})
    arrays.update({f"lm_{k}": v for k, v in mesh.landmarks.items()})
    arrays.update({f"ol_{k}": v for k, v in mesh.outline.items()})
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_bytes(buf.getvalue())
    os.replace(tmp, path)


def _load(path: Path) -> FaceMesh:
    with np.load(path) as z:
        return FaceMesh(vertices=z["vertices"], triangles=z["triangles"], region=z["region"],
                        subregions={k[4:]: z[k] for k in z.files if k.startswith("sub_")},
                        tint=z["tint"], landmarks={k[3:]: z[k] for k in z.files if k.startswith("lm_")},
                        lod=int(z["lod"]), outline={k[3:]: z[k] for k in z.files if k.startswith("ol_")})


@cache
def build_head(lod: int = 0) -> FaceMesh:
    """The default head at a level of detail: 0 (~2,500 vertices), 1 (~10k), 2 (~40k)."""
    if lod not in (0, 1, 2, 3):
        raise ValueError(f"level of detail {lod} out of range; valid: 0, 1, 2, 3")
    path = _cache_dir() / f"head-lod{lod}-{_key(lod)}.npz"
    try:
        return _load(path)
    except (OSError, ValueError, KeyError):
        pass
    with _building(path):
        try:
            return _load(path)      # another process built it while this one waited
        except (OSError, ValueError, KeyError):
            pass
        from puppeteer.face.head.build import build  # noqa: PLC0415 - build.py imports this package: a cycle at module level
        mesh = build(head_params(), lod)
        for arr in (mesh.vertices, mesh.triangles, mesh.region, mesh.tint, *mesh.outline.values()):
            arr.setflags(write=False)
        try:
            _save(mesh, path)
        except OSError:
            pass   # a read-only home only costs the rebuild next time
    return mesh


@contextmanager
def _building(path: Path) -> Iterator[None]:
    """Hold an exclusive lock beside the cache file while the head is built.

    Processes that start together with an empty cache (the batch pool's workers, the test
    suite's workers, two live windows) would otherwise each spend the 20-30 s build on the same
    head; with the lock the first builds it and the others wait for it and load its file. Where
    no lock can be taken (no fcntl, a read-only cache folder) each process builds, as before.
    """
    try:
        import fcntl  # noqa: PLC0415 - POSIX only; elsewhere every process builds for itself
        path.parent.mkdir(parents=True, exist_ok=True)
        handle = open(path.with_suffix(".lock"), "a+b")
    except (ImportError, OSError):
        yield
        return
    try:
        try:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        except OSError:
            pass        # a file system without locks: build without waiting
        yield
    finally:
        handle.close()  # closing releases the lock
