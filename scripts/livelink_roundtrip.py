"""Export takes with --livelink, import them again, and measure what changed: the largest
difference of the 52 ARKit weights and of the posed face's vertices (cm), per kind of take.

    PYTHONPATH=. python3 scripts/livelink_roundtrip.py [TAKE ...]

Without arguments it measures synthetic takes (every imported control; the same with an
asymmetric inner brow; blends: blink, procerus, AU12, zygomatic minor; every control and
expression at random) and the Live Link Face sample in tests/data/livelink/. Given takes
(take files, OpenFace or Live Link Face CSVs), it measures those.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from puppeteer.face.arkit import arkit_table
from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.mapping.space import mapping_space
from puppeteer.takes import format as fmt
from puppeteer.takes.livelink import write_livelink
from puppeteer.takes.load import load_any
from puppeteer.takes.take import Take

ROOT = Path(__file__).resolve().parents[1]


def synthetic(targets: list[str], frames: int = 60, seed: int = 1) -> Take:
    space = mapping_space()
    rng = np.random.default_rng(seed)
    cols = []
    for t in targets:
        phase = rng.uniform(0, 6)
        wave = 0.5 + 0.45 * np.sin(np.arange(frames) / 5 + phase)
        if ":" in t:
            cols.append(wave * 0.8)
        else:
            c = space.control(t)
            cols.append(np.clip(wave * (c.high - c.low) + c.low, c.low, c.high))
    header = fmt.header(space, 30.0)
    header["targets"], header["rest"] = targets, fmt.rest_of(space, targets)
    return Take(header, targets, np.arange(frames) / 30.0, np.column_stack(cols), complete=True)


def measure(name: str, take: Take, rig) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "take.csv"
        write_livelink(take, path)
        back = load_any(path)
    ta, tb = arkit_table(take.space), arkit_table(back.space)
    sa, sb = FaceState(take.space), FaceState(back.space)
    dw = dv = 0.0
    for i in range(take.n_frames):
        a, b = take.state(i, sa), back.state(i, sb)
        dw = max(dw, float(np.abs(ta.weights(a) - tb.weights(b)).max()))
        if i % 5 == 0:
            dv = max(dv, float(np.abs(rig.solve(a) - rig.solve(b)).max()))
    print(f"{name:58} frames {take.n_frames:4}  max weight diff {dw:.2e}  max vertex diff {dv:.4f} cm")


def main(argv: list[str]) -> int:
    rig = default_rig(0)
    if argv:
        for p in argv:
            measure(p, load_any(p), rig)
        return 0
    space = mapping_space()
    table = arkit_table(space)
    imported = table.imported_controls() + ["head_yaw", "head_pitch", "head_roll"]
    sym = synthetic(imported)
    sym.values[:, sym.targets.index("frontalis_inner_left")] = sym.column("frontalis_inner_right")
    measure("every imported control, inner brows together", sym, rig)
    measure("every imported control, inner brows apart", synthetic(imported), rig)
    measure("blends: blink, procerus, AU12, zygomatic_minor_left",
            synthetic(["blink", "procerus", "au:AU12", "zygomatic_minor_left"]), rig)
    everything = [c.name for c in space.controls] + [f"expression:{e}" for e in space.expressions[:2]]
    measure("every control and two expressions at once", synthetic(everything, seed=4), rig)
    measure("the app's sample (tests/data/livelink), imported then round-tripped",
            load_any(ROOT / "tests" / "data" / "livelink" / "S07-001-head.csv"), rig)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
