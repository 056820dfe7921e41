"""Live Link Face CSV (Epic's iPhone capture app) as a take, and a take as one.

The format, as the app exports a take (File > Export > CSV) and as Unreal's LiveLinkFaceImporter,
the Maya and MotionBuilder importers and Blender add-ons read it; the test fixture
``tests/data/livelink/S07-001-head.csv`` is the start of a take the app wrote (see its NOTICE):

- 63 columns: ``Timecode``, ``BlendShapeCount`` (61: the 52 shapes and 9 angles), the 52 ARKit
  shapes with capitalised names in ``COLUMNS`` order (the app's, which is Unreal's
  EARFaceBlendShape order: JawRight before JawLeft, MouthRight before MouthLeft), then
  ``HeadYaw, HeadPitch, HeadRoll, LeftEyeYaw, LeftEyePitch, LeftEyeRoll, RightEyeYaw,
  RightEyePitch, RightEyeRoll`` in radians;
- ``Timecode`` is ``HH:MM:SS:FF.fff``, the time of day at a timecode rate (FF frames, .fff a
  fraction of one), 60 in the app's default; the capture runs at 30 or 60 fps below it;
- weights 0..1 with ten decimals.

Reading: columns are found by name (any order, names case-insensitive, ``BlendshapeCount``
too); missing shapes read 0. The 52 weights become face controls through ``configs/arkit.toml``
inverted (``face/arkit.py``). The head angles become head_yaw/pitch/roll (-1..1 for +-45
degrees) with the signs the app's eye angles show in the fixture: yaw + towards the subject's
right (the eyes looking to the subject's left have negative yaw, with eyeLookOutLeft and
eyeLookInRight), pitch + down (eyeLookDown frames have positive pitch); roll + tilts the top of
the head towards the subject's right. Gaze comes from the eyeLook shapes (what the table
reads); the eye angles are written, not read. The timecode rate is not in the file: it is the
smallest of 24, 25, 30, 48, 50, 60, 120 above every FF of a take that holds a whole second,
60 (the app's default) for a shorter one; a row's time is its timecode minus the first row's.

Writing: one row per frame of the take, timecode from the take's start (its wall-clock start,
``start_unix`` in its header, in local time; an imported Live Link Face take keeps its first
timecode; midnight when there is neither) at 60 fps timecode, the 52 weights of
each frame (after the expression layer), the head and eye angles from the head and gaze controls.
The file is written beside its name and renamed into place, so a failed export leaves no half file.
"""

from __future__ import annotations

import csv
import io
import math
import os
import re
import tempfile
import time as _time
from pathlib import Path

import numpy as np

from puppeteer.errors import UserError
from puppeteer.face.arkit import ARKIT_SHAPES, arkit_table
from puppeteer.face.controls import ControlSpace, FaceState
from puppeteer.face.eyes import default_config
from puppeteer.mapping.space import mapping_space
from puppeteer.render.head_pose import HEAD_RANGE
from puppeteer.takes import format as fmt
from puppeteer.takes.take import Take

#: the app's 52 shape columns, in its order (ARKit names, capitalised)
SHAPE_COLUMNS = (
    "EyeBlinkLeft", "EyeLookDownLeft", "EyeLookInLeft", "EyeLookOutLeft", "EyeLookUpLeft", "EyeSquintLeft",
    "EyeWideLeft", "EyeBlinkRight", "EyeLookDownRight", "EyeLookInRight", "EyeLookOutRight", "EyeLookUpRight",
    "EyeSquintRight", "EyeWideRight", "JawForward", "JawRight", "JawLeft", "JawOpen", "MouthClose",
    "MouthFunnel", "MouthPucker", "MouthRight", "MouthLeft", "MouthSmileLeft", "MouthSmileRight",
    "MouthFrownLeft", "MouthFrownRight", "MouthDimpleLeft", "MouthDimpleRight", "MouthStretchLeft",
    "MouthStretchRight", "MouthRollLower", "MouthRollUpper", "MouthShrugLower", "MouthShrugUpper",
    "MouthPressLeft", "MouthPressRight", "MouthLowerDownLeft", "MouthLowerDownRight", "MouthUpperUpLeft",
    "MouthUpperUpRight", "BrowDownLeft", "BrowDownRight", "BrowInnerUp", "BrowOuterUpLeft",
    "BrowOuterUpRight", "CheekPuff", "CheekSquintLeft", "CheekSquintRight", "NoseSneerLeft",
    "NoseSneerRight", "TongueOut",
)
ANGLE_COLUMNS = ("HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll",
                 "RightEyeYaw", "RightEyePitch", "RightEyeRoll")
COLUMNS = ("Timecode", "BlendShapeCount") + SHAPE_COLUMNS + ANGLE_COLUMNS
BLENDSHAPE_COUNT = len(SHAPE_COLUMNS) + len(ANGLE_COLUMNS)      # 61, as the app writes
TIMECODE_RATES = (24, 25, 30, 48, 50, 60, 120)
WRITE_RATE = 60
_TIMECODE = re.compile(r"^(\d{1,2}):(\d{2}):(\d{2})[:;](\d{1,3})(\.\d+)?$")
# ARKit name (eyeBlinkLeft) of each column, and where it is in ARKIT_SHAPES
_ARKIT_INDEX = {c: ARKIT_SHAPES.index(c[0].lower() + c[1:]) for c in SHAPE_COLUMNS}


def is_livelink(names: list[str]) -> bool:
    """True for a header with Live Link Face's Timecode and BlendShapeCount columns."""
    lower = {n.strip().lower() for n in names}
    return "timecode" in lower and "blendshapecount" in lower


def header_of(path: Path) -> list[str]:
    """The first row of a CSV file (for telling Live Link Face from OpenFace)."""
    try:
        with path.open(encoding="utf-8-sig", errors="replace", newline="") as fh:
            return next(csv.reader([fh.readline()]), [])
    except OSError as exc:
        raise UserError(f"cannot read {path}: {exc.strerror or exc}") from None


def parse_timecode(text: str) -> tuple[int, float]:
    """(seconds of the day, frames) of ``HH:MM:SS:FF[.fff]``; ValueError if it is not one."""
    m = _TIMECODE.match(text.strip())
    if not m:
        raise ValueError(text)
    h, mi, s, f = (int(g) for g in m.groups()[:4])
    return h * 3600 + mi * 60 + s, f + (float(m.group(5)) if m.group(5) else 0.0)


def timecode(seconds: float, rate: int = WRITE_RATE) -> str:
    """``HH:MM:SS:FF.fff`` of a time of day in seconds, at ``rate`` frames a second."""
    seconds %= 86400.0
    whole = math.floor(seconds + 1e-9)
    frames = (seconds - whole) * rate
    if frames >= rate - 5e-4:             # would print as FF = rate
        whole, frames = whole + 1, 0.0
    h, rest = divmod(int(whole) % 86400, 3600)
    m, s = divmod(rest, 60)
    return f"{h:02d}:{m:02d}:{s:02d}:{int(frames):02d}.{round((frames % 1) * 1000) % 1000:03d}"


def timecode_rate(stamps: list[tuple[int, float]]) -> int | None:
    """The timecode rate of (seconds, frames) stamps: the smallest standard rate above every
    frame number once the take holds a whole second (its seconds field takes 3 values); a
    shorter take cannot show its rate and is read at the app's default 60 (None: no rate fits)."""
    top = max(f for _, f in stamps)
    if len({s for s, _ in stamps}) < 3 and top < WRITE_RATE:
        return WRITE_RATE
    return next((r for r in TIMECODE_RATES if r > top), None)


def load_livelink(path: Path | str, space: ControlSpace | None = None, rig=None) -> Take:
    """Read a Live Link Face CSV as a take of face controls; UserError naming the file if unusable."""
    path = Path(path)
    space = space or mapping_space()
    try:
        text = path.read_text(encoding="utf-8-sig", errors="replace")
    except OSError as exc:
        raise UserError(f"cannot read Live Link Face file {path}: {exc.strerror or exc}") from None
    rows = [r for r in csv.reader(io.StringIO(text)) if r]
    if not rows or not is_livelink(rows[0]):
        raise UserError(f"{path}: not a Live Link Face CSV (no Timecode and BlendShapeCount columns)")
    names = [n.strip().lower() for n in rows[0]]
    col = {n: i for i, n in enumerate(names)}
    body = [r for r in rows[1:] if len(r) == len(names)]
    skipped = len(rows) - 1 - len(body)
    if not body:
        raise UserError(f"{path}: no frames (a header and no rows of {len(names)} columns)")
    stamps = []
    for k, r in enumerate(body):
        try:
            stamps.append(parse_timecode(r[col["timecode"]]))
        except ValueError:
            raise UserError(f"{path}: row {k + 2}: timecode {r[col['timecode']]!r} is not HH:MM:SS:FF.fff") from None
    rate = timecode_rate(stamps)
    if rate is None:
        raise UserError(f"{path}: timecode frames up to {max(f for _, f in stamps):g}: no timecode rate "
                        f"({', '.join(map(str, TIMECODE_RATES))}) has that many")
    day = np.array([s + f / rate for s, f in stamps])
    day = np.where(day < day[0] - 43200, day + 86400, day)       # a take across midnight
    weights = np.zeros((len(body), len(ARKIT_SHAPES)))
    missing = []
    for name in SHAPE_COLUMNS:
        j = col.get(name.lower())
        if j is None:
            missing.append(name)
            continue
        weights[:, _ARKIT_INDEX[name]] = [_number(r[j]) for r in body]
    table = arkit_table(space, rig)
    levels = table.levels_of_weights(np.nan_to_num(np.clip(weights, 0.0, 1.0)))
    targets = table.imported_controls()
    columns = [levels[:, space.index[t]] for t in targets]
    for name, column, sign in (("head_yaw", "headyaw", -1.0), ("head_pitch", "headpitch", -1.0),
                               ("head_roll", "headroll", -1.0)):
        if name in space.index and column in col:
            radians = np.nan_to_num(np.array([_number(r[col[column]]) for r in body]))
            targets.append(name)
            columns.append(np.clip(sign * np.degrees(radians) / HEAD_RANGE, -1.0, 1.0))
    order = np.argsort(day, kind="stable")
    times = day[order] - day[order][0]
    values = np.stack(columns, axis=1)[order]
    fps = (len(times) - 1) / float(times[-1]) if len(times) > 1 and times[-1] > 0 else 60.0
    header = fmt.header(space, round(fps, 3), source={
        "kind": "livelink", "file": path.name, "timecode_rate": rate,
        "first_timecode": body[int(order[0])][col["timecode"]]})
    header["targets"], header["rest"] = targets, fmt.rest_of(space, targets)
    take = Take(header, targets, times, values, complete=True, path=path)
    if missing:
        take.problems.append(f"no column for {', '.join(missing)}: read as 0")
    if skipped:
        take.problems.append(f"{skipped} rows without {len(names)} columns: skipped")
    return take


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        return 0.0
    return value if math.isfinite(value) else 0.0


def livelink_rows(take: Take, rig=None) -> list[list[str]]:
    """The data rows of a take as Live Link Face CSV (``COLUMNS`` order)."""
    table = arkit_table(take.space, rig)
    eye = default_config().ranges["right"]
    start_day = _start_of_day(take)
    origin = float(take.times[0]) if take.n_frames else 0.0
    state = FaceState(take.space)
    rows = []
    index = take.space.index
    for i in range(take.n_frames):
        take.state(i, state)
        weights = table.weights(state)
        levels = state.levels
        yaw, pitch, roll = (float(levels[index[n]]) if n in index else 0.0
                            for n in ("head_yaw", "head_pitch", "head_roll"))
        gx = float(levels[index["gaze_x"]]) if "gaze_x" in index else 0.0
        gy = float(levels[index["gaze_y"]]) if "gaze_y" in index else 0.0
        eye_yaw = -math.radians(gx * eye.yaw)                      # + towards the subject's right
        eye_pitch = -math.radians(gy * (eye.up if gy >= 0 else eye.down))   # + down
        head = [math.radians(-v * HEAD_RANGE) for v in (yaw, pitch, roll)]
        row = [timecode(start_day + float(take.times[i]) - origin), str(BLENDSHAPE_COUNT)]
        row += [f"{weights[_ARKIT_INDEX[c]]:.10f}" for c in SHAPE_COLUMNS]
        row += [f"{v:.10f}" for v in head + [eye_yaw, eye_pitch, 0.0, eye_yaw, eye_pitch, 0.0]]
        rows.append(row)
    return rows


def _start_of_day(take: Take) -> float:
    """Seconds of the day the take started: a Live Link Face take's first timecode, else the
    take's SMPTE start timecode (``Take.timecode``: from the wall clock or chased from MIDI Time
    Code while recording), else its wall-clock start (local time), else midnight."""
    source = take.header.get("source") or {}
    if source.get("kind") == "livelink":
        try:
            seconds, frames = parse_timecode(str(source.get("first_timecode", "")))
            return seconds + frames / float(source.get("timecode_rate") or WRITE_RATE)
        except ValueError:
            pass
    if take.timecode is not None:
        return take.timecode.time
    unix = take.header.get("start_unix")
    if not isinstance(unix, (int, float)) or isinstance(unix, bool):
        return 0.0
    t = _time.localtime(unix)
    return t.tm_hour * 3600 + t.tm_min * 60 + t.tm_sec + (unix % 1.0)


def write_livelink(take: Take, path: Path | str, rig=None) -> int:
    """Write the take as a Live Link Face CSV; returns the number of rows."""
    path = Path(path)
    if not path.parent.is_dir():
        raise UserError(f"cannot write {path}: no folder {str(path.parent)!r}")
    rows = livelink_rows(take, rig)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as fh:
            out = csv.writer(fh, lineterminator="\n")
            out.writerow(COLUMNS)
            out.writerows(rows)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None
    return len(rows)
