"""Fuzzing the readers of files from outside: takes, OpenFace CSVs, MIDI files, OBJ meshes, TOML.

Each reader either returns something within its documented bounds (finite numbers, a day at
most) or raises UserError: one line, never another exception. Inputs include long lines and
deep nesting, since those found the quadratic and recursive paths.
"""

import json
import math
import struct

import numpy as np
from hypothesis import HealthCheck, given, settings, strategies as st

from puppeteer.configfile.positions import Positions
from puppeteer.configfile.reader import parse as parse_toml
from puppeteer.errors import UserError
from puppeteer.face.anymesh.obj import MAX_COORDINATE, parse_obj
from puppeteer.takes import format as fmt
from puppeteer.inputs.midi.file import MAX_SECONDS, tracks
from puppeteer.takes.openface import load_openface
from puppeteer.takes.reader import parse_take

FAST = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                       HealthCheck.too_slow])
numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**12, 10**12),
                    st.sampled_from(["1e9", "NaN", "-Infinity", "", "x"]))
nested = st.integers(0, 3000).map(lambda n: "[" * n + "]" * (n // 2))
json_values = st.recursive(st.one_of(st.none(), st.booleans(), st.floats(), st.text(max_size=5)),
                           lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=3), inner,
                                                                                       max_size=3),
                           max_leaves=10)

HEADER = json.dumps({"type": "header", "format": fmt.FORMAT, "version": fmt.VERSION, "fps": 30.0,
                     "targets": ["jaw_open", "mentalis"]})


def record(kind, t, v, extra):
    body = {"type": kind, "i": 1, "t": t, "v": v, "device": "d", "control": "c", "raw": 1, "value": v}
    body.update(extra)
    try:
        return json.dumps(body)
    except (TypeError, ValueError):
        return json.dumps(body, default=str)


lines = st.one_of(
    st.builds(record, st.sampled_from(["frame", "event", "mark", "gap", "end", "other"]), numbers,
              st.one_of(st.lists(numbers, max_size=3), numbers), st.dictionaries(st.text(max_size=3), json_values,
                                                                                   max_size=2)),
    nested, st.text(max_size=60), st.binary(max_size=40).map(lambda b: b.decode("latin-1")))


@FAST
@given(st.lists(lines, max_size=25), st.booleans())
def test_take_reader(body, torn):
    data = "\n".join([HEADER, *body]) + ("" if torn else "\n")
    try:
        take = parse_take(data.encode("utf-8", "surrogatepass"))
    except UserError:
        return
    assert np.isfinite(take.values).all() and np.isfinite(take.times).all()
    assert take.duration <= fmt.MAX_SECONDS
    assert all(math.isfinite(e.time) and abs(e.time) <= fmt.MAX_SECONDS for e in take.events)


@FAST
@given(rows=st.lists(st.lists(numbers.map(str), min_size=5, max_size=6), max_size=20), deep=nested)
def test_openface_reader(rows, deep, tmp_path_factory):
    path = tmp_path_factory.mktemp("of") / "clip.csv"
    text = "frame,timestamp,confidence,success,AU12_r\n" + "".join(",".join(r) + "\n" for r in rows) + deep
    path.write_text(text)
    try:
        take = load_openface(path)
    except UserError:
        return
    assert np.isfinite(take.values).all() and take.duration <= fmt.MAX_SECONDS
    assert 1.0 <= take.fps <= 1000.0


def smf(division, ntracks, chunks):
    out = b"MThd" + struct.pack(">IHHH", 6, 1, ntracks, division)
    for body in chunks:
        out += b"MTrk" + struct.pack(">I", len(body)) + body
    return out


vlq = st.sampled_from([b"\x00", b"\x7f", b"\x81\x00", b"\xff\xff\xff\x7f", b"\x8f\xff\xff\x7f"])
event = st.one_of(st.sampled_from([b"\xb0\x07\x40", b"\x90\x3c\x7f", b"\xff\x51\x03\x00\x00\x01",
                                   b"\xff\x51\x03\xff\xff\xff", b"\xff\x2f\x00", b"\xf0\x01\xf7"]),
                  st.binary(max_size=6))
track = st.lists(st.builds(lambda d, e: d + e, vlq, event), max_size=12).map(b"".join)


@FAST
@given(division=st.integers(0, 0xFFFF), chunks=st.lists(track, max_size=4), extra_tracks=st.integers(0, 3))
def test_midi_file_reader(division, chunks, extra_tracks, tmp_path_factory):
    path = tmp_path_factory.mktemp("mid") / "f.mid"
    path.write_bytes(smf(division, len(chunks) + extra_tracks, chunks))
    try:
        found = tracks(path)
    except UserError:
        return
    for _, msgs, _ in found:
        assert all(0.0 <= t <= MAX_SECONDS for t, _ in msgs)


obj_line = st.one_of(
    st.builds(lambda *c: "v " + " ".join(c), *[numbers.map(str)] * 3),
    st.builds(lambda *c: "f " + " ".join(c), *[st.integers(-5, 12).map(str)] * 3),
    st.text(max_size=30), st.just("v " + "1" * 400))


@FAST
@given(st.lists(obj_line, max_size=30))
def test_obj_reader(body):
    try:
        mesh = parse_obj("\n".join(body), "m.obj")
    except UserError:
        return
    assert np.isfinite(mesh.vertices).all() and np.abs(mesh.vertices).max() <= MAX_COORDINATE
    assert mesh.triangles.min() >= 0 and mesh.triangles.max() < len(mesh.vertices)


toml_line = st.one_of(
    st.builds(lambda k, v: f"{k} = {v}", st.from_regex(r"[a-z]{1,5}(\.[a-z]{1,3}){0,40}", fullmatch=True),
              st.sampled_from(["1", "nan", "-inf", "[1, [2, inf]]", "{ a = nan }", '"x"', "+inf"])),
    st.builds(lambda n, s: "[" + " " * s + ".".join(["a"] * n) + " " * s + "]", st.integers(1, 400),
              st.integers(0, 2000)),
    nested, st.text(max_size=60))


@FAST
@given(st.lists(toml_line, max_size=15))
def test_toml_reader(body):
    text = "\n".join(body)
    Positions(text)                    # linear on any text, never raises
    try:
        doc = parse_toml(text, "f.toml", allow_empty=True)
    except UserError as exc:
        assert "\n" not in str(exc)
        return
    stack = [doc.data]
    while stack:                       # nothing non-finite gets past the reader
        value = stack.pop()
        if isinstance(value, dict):
            stack.extend(value.values())
        elif isinstance(value, list):
            stack.extend(value)
        elif isinstance(value, float):
            assert math.isfinite(value)
