"""OpenFace 2 CSV output as a take: a video analysed by OpenFace drives the face.

What is read, from OpenFace's FeatureExtraction CSV (column names may carry the leading space
OpenFace writes, ``" AU12_r"``; every other column, landmarks included, is ignored):

- ``AUxx_r`` intensities -> ``au:AUxx`` targets (spelt as the control space spells them: AU1 or
  AU01). OpenFace rates them 0..5; ``au_scale`` divides by it. ``"auto"`` takes 5 for raw
  OpenFace output (it always has ``AUxx_c`` presence columns, or a value above 1 shows the 0..5
  scale) and 1 for a cleaned file with no ``_c`` columns whose values all lie in 0..1: such files
  (FACSvatar's ``default_clean``, the shared test clip) were divided by 5 already; every value in
  the shared clip is a two-decimal OpenFace value over 5. The choice is written in the header.
  ``AUxx_c`` (presence, 0/1) columns are accepted and not used: the intensity models are
  separate and already read 0 where an AU is absent.
- ``gaze_angle_x/y`` (radians, camera space: +x the subject's left, +y down) -> ``gaze_x/y``.
  OpenFace's gaze includes the head's turn, the face's eyes turn in the head: the head angles
  are subtracted first (small-angle), then the angle is scaled by the eye's range in
  configs/face/eyes.toml (35 degrees to the side, 25 up, 30 down) and clipped to -1..1.
- ``pose_Rx/Ry/Rz`` (radians) -> ``head_pitch`` (+up), ``head_yaw`` (+ subject's left),
  ``head_roll``, -1..1 for +-45 degrees. ``head="centre"`` (default) measures the pose from the
  clip's median, so a person sitting at an angle to their camera faces the viewer; ``"camera"``
  keeps the angles as OpenFace gives them.
- ``success`` = 0 (the tracker lost the face), ``confidence`` below ``min_confidence`` (default
  0.5: OpenFace's own visualiser hides tracking below it), or a cell that is empty or not a
  number: the frame holds the last good frame's values (rest before the first one); each kind
  is counted in the take's notes. ``face_id``: one face is imported (``face``; default the first).

Bounds: a clip longer than a day (``format.MAX_SECONDS``) is refused, rows without a readable
timestamp are dropped, and a clip with none is refused with one line.
"""

from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path

import numpy as np

from puppeteer.errors import UserError
from puppeteer.face.controls import ControlSpace
from puppeteer.mapping.space import mapping_space
from puppeteer.render.head_pose import HEAD_RANGE  # degrees at head_* = 1
from puppeteer.takes import format as fmt
from puppeteer.takes.take import Take

AU_COLUMN = re.compile(r"^AU(\d+)_r$")
AU_SCALES = ("auto", "1", "5")
HEADS = ("centre", "camera")
MIN_CONFIDENCE = 0.5


def au_target(space: ControlSpace, number: int) -> str:
    """``au:AU12`` in the spelling the control space uses (AU1 or AU01), OpenFace's if neither."""
    for name in (f"AU{number:02d}", f"AU{number}"):
        if name in space.action_units:
            return f"au:{name}"
    return f"au:AU{number:02d}"


def _eye_range() -> tuple[float, float, float]:
    from puppeteer.face.eyes import default_config  # noqa: PLC0415 - the eye config only when gaze columns are read
    r = default_config().ranges["right"]
    return r.yaw, r.up, r.down


def _rows(path: Path) -> tuple[list[str], list[list[str]]]:
    try:
        text = path.read_text(encoding="utf-8-sig", errors="replace")
    except OSError as exc:
        raise UserError(f"cannot read OpenFace file {path}: {exc.strerror or exc}") from None
    reader = csv.reader(io.StringIO(text))
    try:
        names = [n.strip() for n in next(reader)]
    except StopIteration:
        raise UserError(f"{path}: empty file; expected OpenFace CSV output") from None
    return names, [row for row in reader if row]


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        return math.nan
    return value if math.isfinite(value) else math.nan


def load_openface(path: Path | str, au_scale: str = "auto", head: str = "centre", face: int | None = None,
                  space: ControlSpace | None = None, min_confidence: float = MIN_CONFIDENCE) -> Take:
    """Read an OpenFace 2 CSV file as a take; UserError naming the file for anything unusable."""
    path = Path(path)
    if not (isinstance(min_confidence, (int, float)) and 0.0 <= min_confidence <= 1.0):
        raise UserError(f"bad --min-confidence {min_confidence!r}; expected a number in 0..1 (default {MIN_CONFIDENCE})")
    if str(au_scale) not in AU_SCALES:
        raise UserError(f"bad --au-scale {au_scale!r}; valid: {', '.join(AU_SCALES)}")
    if head not in HEADS:
        raise UserError(f"bad --head {head!r}; valid: {', '.join(HEADS)}")
    space = space or mapping_space()
    names, rows = _rows(path)
    col = {n: i for i, n in enumerate(names)}
    aus = sorted((int(m.group(1)), col[n]) for n in names if (m := AU_COLUMN.match(n)))
    if "timestamp" not in col or not (aus or "gaze_angle_x" in col):
        raise UserError(f"{path}: not OpenFace output (no timestamp and AUxx_r/gaze_angle columns); "
                        f"columns: {', '.join(names[:8])}{', ...' if len(names) > 8 else ''}")
    rows = [r for r in rows if len(r) == len(names)]
    if "face_id" in col:
        ids = [r[col["face_id"]].strip() for r in rows]
        chosen = str(face) if face is not None else (ids[0] if ids else "0")
        if face is not None and chosen not in ids:
            raise UserError(f"{path}: no face_id {face}; valid: {', '.join(sorted(set(ids)))}")
        rows = [r for r, i in zip(rows, ids) if i == chosen]
    if not rows:
        raise UserError(f"{path}: no frames")
    data = np.array([[_number(r[i]) for i in range(len(names))] for r in rows], dtype=np.float64)
    times = data[:, col["timestamp"]]
    ok = ~np.isnan(times)
    data, times = data[ok], times[ok]
    if not len(data):
        raise UserError(f"{path}: no row has a readable timestamp (a number of seconds)")
    if float(times.max() - times.min()) > fmt.MAX_SECONDS:
        raise UserError(f"{path}: timestamps span {float(times.max() - times.min()):.0f} s, more than a clip "
                        f"may ({fmt.MAX_SECONDS:.0f} s, a day)")
    tracked = data[:, col["success"]] > 0.5 if "success" in col else np.ones(len(data), bool)
    confident = data[:, col["confidence"]] >= min_confidence if "confidence" in col else np.ones(len(data), bool)
    success = tracked & confident

    au_cols = [c for _, c in aus]
    raw_au = data[:, au_cols] if aus else np.zeros((len(data), 0))
    has_c = any(re.match(r"^AU\d+_c$", n) for n in names)
    if au_scale == "auto":
        peak = float(np.nanmax(raw_au[success])) if raw_au.size and success.any() else 0.0
        scale, why = (5.0, "AUxx_c columns: raw OpenFace output, 0..5") if has_c else (
            (5.0, f"values up to {peak:g}: OpenFace's 0..5 scale") if peak > 1.0 else
            (1.0, "no AUxx_c columns and every value within 0..1: already divided by 5"))
    else:
        scale, why = float(au_scale), "given"

    targets: list[str] = []
    columns: list[np.ndarray] = []
    skipped = []
    for k, (number, _) in enumerate(aus):
        target = au_target(space, number)
        if space.action_units and target[3:] not in space.action_units:
            skipped.append(f"AU{number:02d}")   # the AU table has no such unit: nothing would show it
            continue
        targets.append(target)
        columns.append(np.clip(raw_au[:, k] / scale, 0.0, 1.0))
    pose = {k: data[:, col[k]] for k in ("pose_Rx", "pose_Ry", "pose_Rz") if k in col}
    centre = {k: float(np.nanmedian(v[success])) if head == "centre" and success.any() else 0.0
              for k, v in pose.items()}
    pitch = -(pose["pose_Rx"] - centre["pose_Rx"]) if "pose_Rx" in pose else None
    yaw = -(pose["pose_Ry"] - centre["pose_Ry"]) if "pose_Ry" in pose else None
    roll = (pose["pose_Rz"] - centre["pose_Rz"]) if "pose_Rz" in pose else None
    if "gaze_angle_x" in col and "gaze_angle_y" in col:
        side, up, down = _eye_range()
        # eye in head = gaze in camera space minus the head's own turn (camera, not centred)
        gx = data[:, col["gaze_angle_x"]] + (pose["pose_Ry"] if "pose_Ry" in pose else 0.0)
        gy = -(data[:, col["gaze_angle_y"]] - (pose["pose_Rx"] if "pose_Rx" in pose else 0.0))
        gx_deg, gy_deg = np.degrees(gx), np.degrees(gy)
        targets += ["gaze_x", "gaze_y"]
        columns += [np.clip(gx_deg / side, -1, 1), np.clip(np.where(gy_deg >= 0, gy_deg / up, gy_deg / down), -1, 1)]
    for name, angle in (("head_yaw", yaw), ("head_pitch", pitch), ("head_roll", roll)):
        if angle is not None and name in space.index:
            targets.append(name)
            columns.append(np.clip(np.degrees(angle) / HEAD_RANGE, -1, 1))
    values = np.stack(columns, axis=1) if columns else np.zeros((len(data), 0))
    unreadable = success & np.isnan(values).any(axis=1)
    values = _hold_failed(values, success)
    order = np.argsort(times, kind="stable")
    times, values = times[order] - times[order][0], values[order]
    # the frame rate over the whole clip: OpenFace rounds timestamps to milliseconds
    fps = (len(times) - 1) / float(times[-1]) if len(times) > 1 and times[-1] > 0 else 30.0
    fps = min(max(fps, fmt.FPS_RANGE[0]), fmt.FPS_RANGE[1])
    header = fmt.header(space, round(fps, 3), source={
        "kind": "openface", "file": path.name, "au_scale": scale, "au_scale_reason": why, "head": head,
        "failed_frames": int((~success).sum() + unreadable.sum()), "face": face,
        "min_confidence": min_confidence})
    header["targets"], header["rest"] = targets, fmt.rest_of(space, targets)
    take = Take(header, targets, times, values, complete=True, path=path)
    if skipped:
        take.problems.append(f"{', '.join(skipped)} not in configs/action_units.toml: not imported")
    if not tracked.all():
        take.problems.append(f"{int((~tracked).sum())} frames without a tracked face (success=0): held over")
    doubtful = tracked & ~confident
    if doubtful.any():
        take.problems.append(f"{int(doubtful.sum())} frames with confidence below {min_confidence:g} "
                             "(--min-confidence): held over")
    if unreadable.any():
        take.problems.append(f"{int(unreadable.sum())} frames with an empty or unreadable cell: held over")
    return take


def _hold_failed(values: np.ndarray, success: np.ndarray) -> np.ndarray:
    """Each failed (or unreadable) frame takes the last good frame's values; rest before the first."""
    good = success & ~np.isnan(values).any(axis=1)
    last = np.where(good, np.arange(len(values)), -1)
    last = np.maximum.accumulate(last)
    held = np.where((last >= 0)[:, None], values[np.maximum(last, 0)], 0.0)
    return np.nan_to_num(held)
