"""OpenFace 2 files the tests write themselves, with smiles and blinks at known times.

The real recording (../shared/data/openface, LGPL-3.0 data) is not part of the repository. Tests
of the importer, the exporter and the player use a clip written here instead, in the column layout
OpenFace 2's FeatureExtraction really writes: ``frame, face_id, timestamp, confidence, success``,
gaze vectors and angles, eye landmarks, head pose, face landmarks, shape parameters, then the
``AUxx_r`` intensities (0..5, two decimals) and the ``AUxx_c`` presence flags (with AU28_c, which
has no intensity), every name after the first with the leading space OpenFace writes, values
separated by ", ". ``layout="clean"`` writes FACSvatar's ``default_clean`` form of the same clip
instead (the real recording's form): no face_id, landmarks or ``_c`` columns, intensities already
divided by 5.

The tests that are about the real recording itself use :func:`real_recording`, which skips (with
the reason) when ../shared is not beside the checkout; CI has it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]

SECONDS, FPS = 10.0, 30.0
BLINKS = (1.0, 2.6, 4.3, 6.1, 8.4)        # AU45 peaks (s), each on a frame
BLINK_PEAK, BLINK_WIDTH = 3.5, 0.05       # 0..5 scale; Gaussian sigma (s)
SMILES = (3.0, 7.5)                       # AU12 (and AU06) peaks (s)
SMILE_PEAK, SMILE_WIDTH = 4.0, 0.35
AU_R = (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 45)
AU_C = (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 28, 45)


def _bumps(t: np.ndarray, centres, peak: float, width: float) -> np.ndarray:
    return peak * sum(np.exp(-0.5 * ((t - c) / width) ** 2) for c in centres)


def au_intensities(times: np.ndarray) -> dict[int, np.ndarray]:
    """AU number -> its intensity (0..5, OpenFace's two decimals) at ``times``."""
    t = np.asarray(times, float)
    smile = _bumps(t, SMILES, SMILE_PEAK, SMILE_WIDTH)
    levels = {n: np.zeros_like(t) for n in AU_R}
    levels[12] = smile
    levels[6] = 0.6 * smile                                             # the cheek raiser of a Duchenne smile
    levels[45] = _bumps(t, BLINKS, BLINK_PEAK, BLINK_WIDTH)
    levels[1] = 0.8 + 0.6 * np.sin(2 * math.pi * t / 4.0) ** 2            # brows that never rest
    levels[25] = 0.5 + 0.5 * np.sin(2 * math.pi * t / 2.5) ** 2
    return {n: np.round(np.clip(v, 0.0, 5.0), 2) for n, v in levels.items()}


def head_and_gaze(times: np.ndarray) -> dict[str, np.ndarray]:
    """Head pose and gaze angles (radians, three decimals) at ``times``: slow, always moving."""
    t = np.asarray(times, float)
    pose = {"pose_Rx": 0.10 + 0.08 * np.sin(2 * math.pi * t / 3.1),
            "pose_Ry": -0.05 + 0.20 * np.sin(2 * math.pi * t / 4.7),
            "pose_Rz": 0.03 * np.sin(2 * math.pi * t / 5.3)}
    gaze = {"gaze_angle_x": pose["pose_Ry"] * -1 + 0.25 * np.sin(2 * math.pi * t / 2.3),
            "gaze_angle_y": pose["pose_Rx"] + 0.15 * np.cos(2 * math.pi * t / 1.9)}
    return {k: np.round(v, 3) for k, v in {**gaze, **pose}.items()}


def _raw_names() -> list[str]:
    names = ["frame", "face_id", "timestamp", "confidence", "success"]
    names += [f"gaze_{e}_{a}" for e in (0, 1) for a in "xyz"] + ["gaze_angle_x", "gaze_angle_y"]
    names += [f"eye_lmk_{a}_{i}" for a in ("x", "y", "X", "Y", "Z") for i in range(56)]
    names += ["pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz"]
    names += [f"{a}_{i}" for a in ("x", "y", "X", "Y", "Z") for i in range(68)]
    names += ["p_scale", "p_rx", "p_ry", "p_rz", "p_tx", "p_ty"] + [f"p_{i}" for i in range(34)]
    names += [f"AU{n:02d}_r" for n in AU_R] + [f"AU{n:02d}_c" for n in AU_C]
    return names


def write_openface(path: Path, seconds: float = SECONDS, fps: float = FPS, layout: str = "raw",
                   lost: tuple[int, int] | None = None, second_face: bool = False) -> Path:
    """Write the clip to ``path``. ``lost=(a, b)``: frames a..b-1 lost by the tracker (success 0,
    -1 intensities as OpenFace writes them); ``second_face``: a second, still face (face_id 1)
    after every frame of the first (raw layout only)."""
    n = int(round(seconds * fps)) + 1
    times = np.round(np.arange(n) / fps, 3)                             # OpenFace: milliseconds
    au, angles = au_intensities(times), head_and_gaze(times)
    if layout == "clean":
        names = ["frame", "timestamp", "confidence", "success", "gaze_angle_x", "gaze_angle_y",
                 "pose_Rx", "pose_Ry", "pose_Rz"] + [f"AU{k:02d}_r" for k in AU_R]
        lines = [",".join(names)]
        for i in range(n):
            ok = lost is None or not lost[0] <= i < lost[1]
            row = [str(i), f"{times[i]:g}", "0.98" if ok else "0", "1" if ok else "0"]
            row += [f"{angles[k][i]:g}" for k in names[4:9]]
            row += [f"{au[k][i] / 5:g}" if ok else "-1" for k in AU_R]
            lines.append(",".join(row))
        path.write_text("\n".join(lines) + "\n")
        return path
    if layout != "raw":
        raise ValueError(f"layout {layout!r}: raw or clean")
    names = _raw_names()
    at = {name: i for i, name in enumerate(names)}
    lines = [", ".join(names)]
    for i in range(n):
        ok = lost is None or not lost[0] <= i < lost[1]
        for face in (0, 1) if second_face else (0,):
            row = ["0"] * len(names)
            row[at["frame"]], row[at["face_id"]], row[at["timestamp"]] = str(i + 1), str(face), f"{times[i]:.3f}"
            row[at["confidence"]], row[at["success"]] = ("0.98", "1") if ok else ("0.03", "0")
            for k, v in angles.items():
                row[at[k]] = f"{v[i]:.3f}" if face == 0 else "0"
            row[at["pose_Tz"]], row[at["p_scale"]] = "512.3", "1.21"
            for k in AU_R:
                level = au[k][i] if face == 0 else 0.0
                row[at[f"AU{k:02d}_r"]] = f"{level:.2f}" if ok else "-1"    # garbage in lost frames
                row[at[f"AU{k:02d}_c"]] = "1" if ok and level > 1.0 else "0"
            lines.append(", ".join(row))
    path.write_text("\n".join(lines) + "\n")
    return path


def real_recording() -> Path:
    """The real 30 s OpenFace recording in ../shared (CI has it); skip, saying why, without it."""
    for base in (ROOT.parent, ROOT.parent.parent):               # beside the checkout, or a worktree's
        path = base / "shared" / "data" / "openface" / "2people_60fps_p0.csv"
        if path.is_file():
            return path
    pytest.skip("the real OpenFace recording (LGPL-3.0 data, not in the repository) is read from "
                "../shared/data/openface/2people_60fps_p0.csv, which is not beside this checkout")
