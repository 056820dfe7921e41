"""Event lines written by the fast path are byte for byte what ``json.dumps`` writes, for every
kind of value a device or a replayed take can put in an event."""

from __future__ import annotations

import json
import math
import random

from puppeteer.inputs.events import ControlEvent
from puppeteer.takes import format as fmt


def _reference(record: dict) -> bytes:
    try:
        text = json.dumps(record, separators=(",", ":"), allow_nan=False, ensure_ascii=False)
    except (ValueError, TypeError):
        text = json.dumps(fmt._clean(record), separators=(",", ":"), allow_nan=False, ensure_ascii=False)
    return (text + "\n").encode()


ODD_VALUES = [0.0, -0.0, 1.0, 1 / 3, 1e-300, 1e300, 5e-324, 123456789.125, 7, -3, 2 ** 70, True, False,
              math.nan, math.inf, -math.inf, None, "x", 1.5]
ODD_NAMES = ["nanoKONTROL2", "pad \"quoted\" \\ back", "ünïcode ✓", "tab\there", "line\nbreak", "\x00\x1f", ""]


def test_event_lines_equal_json_dumps_for_odd_values_and_names():
    rng = random.Random(5)
    for n in range(3000):
        ev = ControlEvent(rng.choice(ODD_NAMES), rng.choice(ODD_NAMES + ["cc:1:7", "/puppeteer/jaw"]),
                          rng.choice(ODD_VALUES), rng.choice(ODD_VALUES), rng.random() * 100,
                          rng.choice(["cc", "note", "axis", "osc"]), rng.choice([False, True, 0, 1]),
                          rng.choice([0.0, 0.5, 1.0, math.nan, 0]))
        record = fmt.event_record(n, rng.choice(ODD_VALUES[:10]), ev)
        assert fmt.encode(record) == _reference(record), record


def test_other_records_and_extra_keys_take_the_general_path_unchanged():
    records = [fmt.frame_record(3, 0.05, [0.0, 0.25, 1.0]),
               {"type": "event", "i": 1, "t": 0.5, "device": "d", "control": "c", "raw": 1, "value": 0.5,
                "extra": [1, 2]},
               {"type": "event", "i": 1, "t": 0.5, "device": "d", "control": "c", "raw": (1, 2), "value": 0.5},
               {"type": "mark", "t": 1.0, "frames": 45, "events": 900},
               {"type": "gap", "frames": 1, "events": 2, "reason": "disk full"}]
    for record in records:
        assert fmt.encode(record) == _reference(record)
