"""Hypothesis fuzzing of the MIDI byte path through the adapter (simulated device -> ByteStream ->
mido parser -> MidiSource -> decoder): nothing raises, junk is counted, good values hold.

The adapter's template methods run in the test thread (``_open``/``_read``), which is exactly
what its reader thread runs, so every example is deterministic and fast."""

import mido
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.midi import backend, simbackend
from puppeteer.inputs.midi.source import MidiSource
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.loader import parse_mapping
from puppeteer.mapping.space import mapping_space

FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
FADER = mido.Message("control_change", channel=0, control=0, value=77)

MAPPING = """
device = "nanokontrol2"
[[map]]
control = "fader1"
targets = ["zygomatic_major_left", "zygomatic_major_right"]
"""


@pytest.fixture
def rig(sim):
    dev = sim.plug("nanoKONTROL2 (fuzz)", max_sysex=512)
    src = MidiSource(EventQueue(), "nanokontrol2", backend_name=backend.SIM)
    src._open()
    state = FaceState(mapping_space())
    engine = MappingEngine(state, parse_mapping(MAPPING))
    yield dev, src, state, engine
    src._close()


def pump(dev, src, engine, data, now=1.0):
    dev.send_bytes(data)
    events = src._read(0.0) + [e for p in src._ports.values() for e in p.decoder.flush(now + 1, force=True)]
    engine.step(events, now)
    return events


junk_only = st.one_of(
    st.lists(st.integers(0, 0x7F), min_size=1, max_size=64).map(bytes),                 # stray data
    st.lists(st.sampled_from([0xF4, 0xF5, 0xF9, 0xFD, 0xF7]), min_size=1, max_size=16).map(bytes),
    st.tuples(st.sampled_from([0x80, 0x90, 0xA0, 0xB0, 0xE0]), st.integers(0, 15), st.integers(0, 127))
      .map(lambda t: bytes([t[0] | t[1], t[2]])),                                         # truncated
    st.integers(600, 3000).map(lambda n: bytes([0xF0]) + bytes(n % 128 for n in range(n)) + b"\xf7"),
)


@FUZZ
@given(data=st.binary(max_size=512))
def test_random_bytes_never_raise_and_resync(rig, data):
    dev, src, state, engine = rig
    pump(dev, src, engine, data)
    events = pump(dev, src, engine, bytes(FADER.bytes()))
    assert any(e.control == "cc:1:0" and e.raw == FADER.value for e in events)
    assert state.get("zygomatic_major_left") == pytest.approx(FADER.value / 127)


@FUZZ
@given(junk=st.lists(junk_only, min_size=1, max_size=6))
def test_junk_is_counted_and_the_last_good_value_holds(rig, junk):
    dev, src, state, engine = rig
    pump(dev, src, engine, bytes(FADER.bytes()))
    held = state.get("zygomatic_major_right")
    before = sum(src.bad.values())
    # Tune request (0xF6, valid and ignored) cancels running status, as any system common byte
    # does; without it, data bytes after a good CC are legal running-status messages, not junk.
    for chunk in junk:
        pump(dev, src, engine, b"\xf6" + chunk + b"\xf6")
    assert state.get("zygomatic_major_right") == held
    assert sum(src.bad.values()) > before


@FUZZ
@given(status=st.sampled_from([0xF4, 0xF5, 0xF9, 0xFD]), tail=st.binary(max_size=32))
def test_unknown_status_bytes_are_counted(rig, status, tail):
    dev, src, state, engine = rig
    before = src.bad["undefined_status"]
    pump(dev, src, engine, bytes([status]) + tail)
    assert src.bad["undefined_status"] > before


def test_sysex_flood_is_bounded_and_counted(rig):
    dev, src, state, engine = rig
    flood = b"".join(bytes([0xF0]) + bytes(range(128)) * 40 + b"\xf7" for _ in range(50))
    pump(dev, src, engine, flood + bytes(FADER.bytes()))
    assert src.bad["sysex_overflow"] == 50
    assert len(dev.stream._sysex or []) <= dev.stream.max_sysex
    assert state.get("zygomatic_major_left") == pytest.approx(FADER.value / 127)


def test_truncated_pairs_and_nrpn_fragments_never_raise(rig):
    dev, src, state, engine = rig
    fragments = [b"\xb0\x63", b"\xb0\x63\x01\x62", b"\xb0\x06\x40", b"\xb0\x26\x7f", b"\xb0\x20\x01",
                 b"\xb0\x60\x00\xb0\x61\x00", b"\xe0\x7f", b"\xc0", b"\xd0"]
    for chunk in fragments:
        pump(dev, src, engine, chunk)
    assert sum(src.bad.values()) > 0
    assert isinstance(simbackend.get_devices(), list)
