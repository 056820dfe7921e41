"""A take as an exact vertex animation: a PC2 point cache beside an OBJ of the rest mesh.

Blender's Mesh Cache modifier (and 3ds Max, Houdini, Cinema 4D) reads PC2: a 32-byte header
(``POINTCACHE2\\0``, version 1, the point count, the start frame, the sampling step in frames,
the sample count) followed by every sample's points as little-endian float32 x, y, z. Unlike
morph targets, a point cache replays the solver's vertices exactly, parallel muscle combination,
wrinkles and jaw included, so an animator sees in Blender precisely the face the take showed.

The cache holds the skin mesh's vertices in the rig's order; the OBJ written beside it
(``rest_obj_text``) has the same vertices in the same order and no groups, so that an importer
keeps that order (Blender's splits objects by ``g`` groups, which would reorder them).
Frame ``i`` is take time ``start + i / fps``, posed by the frame composer's ``Poser`` exactly as
the video export's frame ``i`` is (``takes/render.py``), so a cache and a video of the same take
at the same rate line up frame by frame. Units are the rig's centimetres, +y up.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.pipeline.compose import Poser
from puppeteer.takes.player import TakePlayer
from puppeteer.takes.render import frame_count
from puppeteer.takes.take import Take

SIGNATURE = b"POINTCACHE2\0"
HEADER = struct.Struct("<12siiffi")     # signature, version, points, start frame, sampling, samples
VERSION = 1


@dataclass(frozen=True)
class PointCache:
    """A PC2 file read back: ``points`` is (samples, points, 3) float32."""

    start: float        # first sample's frame number
    sampling: float     # frames between samples
    points: np.ndarray


def take_vertices(take: Take, rig, fps: float, start: float = 0.0, end: float | None = None,
                  combine: str = "parallel") -> Iterator[np.ndarray]:
    """(N, 3) solved vertices of every export frame of ``take`` at ``fps`` (frame i at take time
    ``start + i / fps``, as ``TakeRenderer.frames``); the array is the poser's, reused."""
    end = take.duration if end is None else min(end, take.duration)
    player = TakePlayer(take)
    poser = Poser(rig, combine)
    origin = float(take.times[0]) + start
    state = FaceState(take.space)
    for i in range(frame_count(max(0.0, end - start), fps)):
        player.state_at(origin + i / fps, state)
        yield poser.pose(state).vertices


def write_pc2(path: Path, frames: Iterator[np.ndarray], n_points: int, start_frame: float = 0.0,
              sampling: float = 1.0) -> int:
    """Write ``frames`` ((n_points, 3) arrays) as a PC2 file; the number of samples written.

    The file is written under a temporary name in the same folder and renamed over ``path``
    only when complete, so an interrupted export never leaves a truncated cache."""
    path = Path(path)
    partial = path.with_name(f".{path.name}.partial")
    samples = 0
    try:
        with open(partial, "wb") as out:
            out.write(HEADER.pack(SIGNATURE, VERSION, n_points, start_frame, sampling, 0))
            for vertices in frames:
                block = np.ascontiguousarray(vertices, dtype="<f4")
                if block.shape != (n_points, 3):
                    raise ValueError(f"frame {samples} has shape {block.shape}, expected ({n_points}, 3)")
                out.write(block.tobytes())
                samples += 1
            out.seek(0)
            out.write(HEADER.pack(SIGNATURE, VERSION, n_points, start_frame, sampling, samples))
        partial.replace(path)
    except OSError as exc:
        partial.unlink(missing_ok=True)
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None
    except BaseException:
        partial.unlink(missing_ok=True)
        raise
    return samples


def read_pc2(path: Path) -> PointCache:
    """Read a PC2 file; UserError for a file that is not one or is cut short."""
    data = Path(path).read_bytes()
    if len(data) < HEADER.size:
        raise UserError(f"{path}: not a PC2 point cache (only {len(data)} bytes)")
    signature, version, points, start, sampling, samples = HEADER.unpack_from(data)
    if signature != SIGNATURE:
        raise UserError(f"{path}: not a PC2 point cache (signature {signature!r})")
    if version != VERSION or points < 0 or samples < 0:
        raise UserError(f"{path}: unsupported PC2 header (version {version}, {points} points, {samples} samples)")
    expected = HEADER.size + samples * points * 12
    if len(data) != expected:
        raise UserError(f"{path}: PC2 file has {len(data)} bytes, its header says {expected}")
    array = np.frombuffer(data, "<f4", offset=HEADER.size).reshape(samples, points, 3)
    return PointCache(start, sampling, array)


def rest_obj_text(vertices: np.ndarray, triangles: np.ndarray, header: list[str]) -> str:
    """The rest mesh as OBJ: one object, the cache's vertex order, no groups and no normals (an
    importer then neither splits nor merges vertices; Blender recomputes smooth normals)."""
    lines = [f"# {h}" for h in header] + ["o puppeteer_face"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in vertices]
    lines.append("s 1")
    lines += [f"f {a} {b} {c}" for a, b, c in triangles + 1]
    return "\n".join(lines) + "\n"
