"""Helpers for the take tests: a fake disk that fills up, synthetic performances, state comparison."""

from __future__ import annotations

import errno
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from puppeteer.pipeline.frame import Frame
from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import ControlEvent

ROOT = Path(__file__).resolve().parents[1]


class FakeDisk:
    """A file object on a disk with ``limit`` bytes free: short writes, then ENOSPC (or ``err``)."""

    def __init__(self, limit: int, err: int = errno.ENOSPC) -> None:
        self.data = bytearray()
        self.limit = limit
        self.err = err
        self.closed = False
        self.refusals = 0

    def write(self, chunk) -> int:
        room = self.limit - len(self.data)
        if room <= 0:
            self.refusals += 1
            raise OSError(self.err, os.strerror(self.err))
        n = min(room, len(chunk))
        self.data += bytes(chunk[:n])
        return n

    def close(self) -> None:
        self.closed = True


def same_state(a: FaceState, b: FaceState) -> bool:
    """Equal levels (bit for bit) and equal non-zero expression and AU intensities."""
    return np.array_equal(a.levels, b.levels) and a.as_dict() == b.as_dict()


def performance(space, frames: int = 240, seed: int = 0, fps: float = 60.0):
    """Yield (Frame, expected FaceState copy) for a random but smooth synthetic performance."""
    rng = np.random.default_rng(seed)
    state = FaceState(space)
    names = [c.name for c in space.controls]
    exprs = list(space.expressions)
    for i in range(frames):
        events = []
        for k in rng.choice(len(names), 3, replace=False):
            c = space.controls[k]
            state.set(c.name, rng.uniform(c.low, c.high))
            events.append(ControlEvent("sim dev", f"cc:1:{k}", int(rng.integers(128)), float(rng.random()),
                                       1000.0 + i / fps, "cc"))
        if exprs:
            state.set(f"expression:{exprs[i % len(exprs)]}", float(rng.random()))
        yield Frame(i, 10.0 + i / fps, state, events), state.copy()


def run_cli(*args: str, preexec=None, timeout: float = 60.0) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "puppeteer", *args], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=timeout, preexec_fn=preexec)


def write_take(path: Path, levels: dict[str, list[float]], fps: float = 30.0) -> Path:
    """A take file whose frames hold ``levels`` (target -> one level per frame), via the recorder."""
    from puppeteer.mapping.space import mapping_space
    from puppeteer.takes.recorder import TakeRecorder
    state = FaceState(mapping_space())
    recorder = TakeRecorder(state.space, path, fps)
    assert recorder.start(), recorder.message
    frames = len(next(iter(levels.values())))
    for i in range(frames):
        for target, values in levels.items():
            state.set(target, values[i])
        recorder.on_frame(Frame(i, i / fps, state, []))
    recorder.stop()
    return path
