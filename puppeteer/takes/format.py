"""The take file format: JSON Lines, one record per line, append-only (spec: docs/takes.md).

Why JSON Lines: every line is complete on its own, so a file cut anywhere by a crash is a valid
take up to its last newline; it is open (any language reads it, ``jq`` and ``grep`` work on it)
and needs no index that a crash could leave stale. Floats are written with Python's shortest
round-trip ``repr``, so a face state read back is bit-for-bit the one recorded.

Record types (the ``type`` key; readers ignore types they do not know):

- ``header`` (first line): format, version, creation time, frame rate, rig identity, the
  mapping used (file names, hashes and full text), the target names of ``frame.v``, rest values.
- ``event``: one raw ControlEvent, before the frame it was drained for (``i``).
- ``frame``: frame number ``i``, take time ``t`` (s), the level of every target ``v``.
- ``mark``: once a second, the counts so far (a reader checks nothing went missing).
- ``gap``: frames and events the writer had to drop (disk full for too long) and why.
- ``end``: a clean close, with the final counts.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import json.encoder
import math
import time
from pathlib import Path

from puppeteer.face.controls import ControlSpace
from puppeteer.inputs.events import ControlEvent
from puppeteer.timecode.smpte import from_seconds, parse_rate, time_of_day

FORMAT = "puppeteer-take"
VERSION = 1
#: bounds on what a take (or a clip or MIDI file read as one) may hold: longer than a day, or a
#: frame rate outside this range, is not a performance but a damaged or hostile file, and
#: rendering it would mean endless frames or a huge allocation
MAX_SECONDS = 24 * 3600.0
FPS_RANGE = (1.0, 1000.0)
MAX_LINE_DEPTH = 32            # nesting of one record's JSON (a record nests two levels)
_quote = json.encoder.encode_basestring      # json's own string escaping (ensure_ascii off)
EVENT_DEFAULTS = {"kind": "cc", "relative": False, "velocity": 0.0}


def rig_identity(rig) -> str:
    """A short hash of what makes a rig's face: mesh vertices, triangles, muscles, controls.

    A take records it so a player can tell the take was made on another head or muscle set.
    """
    h = hashlib.sha256()
    h.update(rig.mesh.vertices.astype("<f8").tobytes())
    h.update(rig.mesh.triangles.astype("<i4").tobytes())
    h.update(json.dumps(rig.muscles.as_dicts(), sort_keys=True).encode())
    h.update(json.dumps(list(rig.controls)).encode())
    return "sha256:" + h.hexdigest()[:16]


def targets_of(space: ControlSpace) -> list[str]:
    """The targets a take records for a control space: every control, expression and AU."""
    return space.targets()


def rest_of(space: ControlSpace, targets: list[str]) -> list[float]:
    return [space.control(t).rest if t in space.index else 0.0 for t in targets]


def mapping_info(mapping) -> dict | None:
    """What a take keeps of the mapping in use: title and each file's name, hash and text."""
    if mapping is None:
        return None
    files = []
    for path in mapping.files:
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError:
            text = None
        files.append({"path": str(path), "sha256": hashlib.sha256(text.encode()).hexdigest() if text else None,
                      "text": text})
    return {"title": mapping.title, "files": files}


def header(space: ControlSpace, fps: float, rig_id: str | None = None, mapping=None,
           source: dict | None = None, now: float | None = None, timecode: dict | None = None) -> dict:
    """The header record of a new take (``now``: wall-clock start, seconds since the epoch;
    ``timecode``: {"timecode": "HH:MM:SS:FF", "timecode_rate": "25", "timecode_source": ...},
    the SMPTE timecode of the first frame, by default from the wall clock at ``now``)."""
    now = time.time() if now is None else now
    targets = targets_of(space)
    if timecode is None:
        rate = parse_rate(default_timecode_rate(fps))
        timecode = {"timecode": str(from_seconds(time_of_day(now), rate)), "timecode_rate": rate.name,
                    "timecode_source": "wall clock"}
    return {**timecode,
        "type": "header", "format": FORMAT, "version": VERSION,
        "created": _dt.datetime.fromtimestamp(now, _dt.timezone.utc).isoformat(timespec="milliseconds"),
        "start_unix": now,
        "fps": float(fps),
        "rig": rig_id,
        "mapping": mapping if isinstance(mapping, dict) or mapping is None else mapping_info(mapping),
        "source": source or {"kind": "live"},
        "targets": targets,
        "rest": rest_of(space, targets),
        "clock": "seconds since the take started (frames: the loop's clock; events: time.monotonic)",
    }


def default_timecode_rate(fps: float) -> str:
    """The timecode rate a take at ``fps`` is stamped with: its own when it is one (24, 25,
    29.97, 30), else 30 (a 60 fps live take counts 30 timecode frames a second, as video does)."""
    for name, value in (("24", 24.0), ("25", 25.0), ("29.97df", 30000 / 1001), ("30", 30.0)):
        if abs(fps - value) < 0.01:
            return name
    return "30"


def event_record(frame: int, t: float, ev: ControlEvent) -> dict:
    rec = {"type": "event", "i": frame, "t": t, "device": ev.device, "control": ev.control,
           "raw": ev.raw, "value": ev.value}
    # the EVENT_DEFAULTS written out: this runs for every event of a recorded frame
    if ev.kind != "cc":
        rec["kind"] = ev.kind
    if ev.relative != False:  # noqa: E712 - the same test as ``value != default`` for any type
        rec["relative"] = ev.relative
    if ev.velocity != 0.0:
        rec["velocity"] = ev.velocity
    return rec


def event_from(rec: dict, origin: float = 0.0) -> ControlEvent:
    """The ControlEvent of an event record, its timestamp ``origin + t``."""
    value = rec["value"]
    return ControlEvent(str(rec["device"]), str(rec["control"]), rec["raw"], float("nan") if value is None else float(value),
                        origin + float(rec["t"]), str(rec.get("kind", "cc")), bool(rec.get("relative", False)),
                        float(rec.get("velocity", 0.0)))


def frame_record(frame: int, t: float, values) -> dict:
    return {"type": "frame", "i": frame, "t": t, "v": [float(v) for v in values]}


_ENCODER = json.JSONEncoder(separators=(",", ":"), allow_nan=False, ensure_ascii=False)
_KEYS = {k: f'"{k}":' for k in ("type", "i", "t", "device", "control", "raw", "value", "kind", "relative",
                                 "velocity")}


def encode(record: dict) -> bytes:
    """One record as a line of UTF-8 JSON.

    NaN and infinities are not JSON: a device that sends them gets ``null`` in their place (and
    anything that is not a number, string or list its ``str``), so junk never stops a take.
    """
    line = _event_line(record) if record.get("type") == "event" else None
    if line is None:
        try:
            line = _ENCODER.encode(record)
        except (ValueError, TypeError):
            line = _ENCODER.encode(_clean(record))
    return (line + "\n").encode()


def _event_line(record: dict) -> str | None:
    """An event record's JSON text, written out as ``json.dumps`` with the options above writes
    it (strings by json's own escaping, numbers by ``repr``), or None for anything but plain
    strings, ints, finite floats and bools under the known keys (the general path takes it).
    Events are most of a take's lines, and a performance sends thousands a second."""
    parts = []
    for key, value in record.items():
        name = _KEYS.get(key)
        if name is None:
            return None
        kind = type(value)
        if kind is str:
            parts.append(name + _quote(value))
        elif kind is float:
            if value - value != 0.0:          # NaN or an infinity: the general path nulls it
                return None
            parts.append(name + float.__repr__(value))
        elif kind is int:
            parts.append(name + int.__repr__(value))
        elif kind is bool:
            parts.append(name + ("true" if value else "false"))
        else:
            return None
    return "{" + ",".join(parts) + "}"


def _clean(value):
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if value is None or isinstance(value, (bool, int, str)):
        return value
    try:
        number = float(value)        # numpy scalars
    except (TypeError, ValueError):
        return str(value)
    return number if math.isfinite(number) else None
