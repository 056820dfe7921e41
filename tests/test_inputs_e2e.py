"""End to end: a simulated nanoKONTROL2, bytes on its wire, through the real MIDI adapter on its
own thread, the default mapping, the face state, the solved mesh and the offscreen frame."""

import time

import mido
import numpy as np
import pytest

from puppeteer import resources
from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.inputs import profiles
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.midi.decode import MidiDecoder
from puppeteer.inputs.open import open_source
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.loader import parse_mapping
from puppeteer.mapping.space import mapping_space
from puppeteer.render.offscreen import OffscreenRenderer

NANO = profiles.get("nanokontrol2")
SMILE = ("zygomatic_major_left", "zygomatic_major_right")


def collect(queue: EventQueue, count: int, timeout: float = 5.0) -> list:
    events = []
    while len(events) < count and queue.wait(timeout):
        events += queue.drain()
    assert len(events) >= count, f"only {len(events)} of {count} events arrived"
    return events


def collect_until(queue: EventQueue, done, timeout: float = 5.0) -> list:
    """Events from ``queue`` until ``done(events)`` holds (or ``timeout`` s, which fails)."""
    events: list = []
    deadline = time.monotonic() + timeout
    while not done(events) and queue.wait(max(0.0, deadline - time.monotonic())):
        events += queue.drain()
    assert done(events), f"not all events arrived: {events}"
    return events


def settle(engine: MappingEngine, events: list, start: float = 0.0, seconds: float = 2.0) -> None:
    """Apply events, then run frames at 60 Hz on a synthetic clock so smoothing settles."""
    engine.step(events, start)
    for i in range(1, int(seconds * 60)):
        engine.step([], start + i / 60)


@pytest.fixture
def nano(sim):
    dev = sim.plug("nanoKONTROL2 (e2e)")
    queue = EventQueue()
    src = open_source("midi:nanokontrol2?backend=sim", queue)
    src.rescan_interval = src.reconnect_interval = 0.02
    with src:
        assert src.wait_until(lambda: src.status == "connected", 3.0)
        engine = MappingEngine(FaceState(mapping_space()))
        engine.load(resources.config_path("mappings", NANO.mapping))
        engine.attach(src)
        yield dev, queue, src, engine


def fader1_sweep(values) -> bytes:
    """Fader 1 moving through ``values`` as a controller sends it: one status, running status after."""
    cc = int(NANO.address_of("fader1").split(":")[2])
    data = [0xB0]
    for v in values:
        data += [cc, v]
    return bytes(data)


def test_fader1_moves_the_smile_in_face_state_mesh_and_frame(nano):
    dev, queue, src, engine = nano
    sweep = list(range(0, 128, 7)) + [127]
    dev.send_bytes(fader1_sweep(sweep))
    settle(engine, collect(queue, len(sweep)))
    state = engine.state
    levels = [state.get(m) for m in SMILE]
    assert levels[0] == levels[1] == pytest.approx(1.0, abs=1e-3)     # the fader is at the top
    untouched = {k for k in state.as_dict() if k not in SMILE}
    assert untouched == set()

    # the mesh: exactly the rig solved with the smile at the mapped level, and visibly moved
    rig = default_rig(0)
    rest = rig.solve(FaceState(state.space))
    posed = rig.solve(state)
    np.testing.assert_array_equal(posed, rig.solve({m: state.get(m) for m in SMILE}))
    moved = np.linalg.norm(posed - rest, axis=1) > 1e-3
    assert moved.sum() > 20
    assert (rig.mesh.vertices[moved, 0] < 0).any() and (rig.mesh.vertices[moved, 0] > 0).any()

    # the frame: pixels change, and where they change is where the moved vertices project
    size = (192, 192)
    with OffscreenRenderer(rig.mesh, size, samples=0) as renderer:
        before = np.asarray(renderer.render(rest), dtype=np.int16)
        after = np.asarray(renderer.render(posed), dtype=np.int16)
        px = renderer.camera("front").project(rig.mesh.vertices[moved], size)
    changed = np.abs(after - before).sum(axis=2) > 12
    assert changed.sum() > 30
    rows, cols = np.nonzero(changed)
    x_lo, x_hi = px[:, 0].min() - 4, px[:, 0].max() + 4
    y_lo, y_hi = size[1] - px[:, 1].max() - 4, size[1] - px[:, 1].min() + 4   # image rows go down
    inside = (cols >= x_lo) & (cols <= x_hi) & (rows >= y_lo) & (rows <= y_hi)
    assert inside.mean() > 0.9


def test_fourteen_bit_cc_and_nrpn_reach_the_face_at_full_resolution(nano, state):
    dev, queue, src, engine = nano
    engine.use(parse_mapping('[[map]]\ncontrol = "cc14:2:1"\ntarget = "jaw_open"\n'
                             '[[map]]\ncontrol = "nrpn:2:300"\ntarget = "mentalis"\n', "x.toml", engine.state.space))
    fine, para = 9001, 12345
    msgs = [("control_change", 1, fine >> 7), ("control_change", 33, fine & 127),
            ("control_change", 99, 300 >> 7), ("control_change", 98, 300 & 127),
            ("control_change", 6, para >> 7), ("control_change", 38, para & 127)]
    for _ in range(5):
        dev.send(*[mido.Message(t, channel=1, control=c, value=v) for t, c, v in msgs])
        events = collect_until(queue, lambda got: any(e.control == "nrpn:2:300" and e.raw == para for e in got))
        if any(e.control == "cc14:2:1" for e in events):
            break
        # No 14-bit event is right only when the MSB and its LSB were stamped further apart than
        # the pair window (a busy host held the sending thread between the two callbacks): by the
        # rule they are then two 7-bit values, and the burst is sent again. Within the window,
        # a missing pair is the bug this test is for.
        stamp = {e.control: e.timestamp for e in events}
        assert stamp["cc:2:33"] - stamp["cc:2:1"] > MidiDecoder.pair_window, events
    engine.step(events, 1.0)
    assert engine.state.get("jaw_open") == pytest.approx(fine / 16383)
    assert engine.state.get("mentalis") == pytest.approx(para / 16383)
    assert round(fine / 16383 * 127) / 127 != pytest.approx(fine / 16383, abs=1e-5)  # beyond 7-bit


def test_button_led_feedback_shows_the_expression_toggle(nano):
    dev, queue, src, engine = nano
    solo1 = NANO.controls["solo1"]
    cc = int(solo1.address.split(":")[2])
    dev.send(mido.Message("control_change", control=cc, value=127),
             mido.Message("control_change", control=cc, value=0))
    settle(engine, collect(queue, 2), 0.0, 1.0)
    assert engine.state.get("expression:happiness") == 1.0
    assert shown(dev, engine, cc) == solo1.on
    engine.state.neutral()                                   # e.g. the neutral action
    settle(engine, [], 1.0, 1.0)
    assert shown(dev, engine, cc) == solo1.off


def shown(dev, engine, cc: int) -> int | None:
    """The value the device last received on ``cc`` once every feedback request has arrived
    (each request for a CC button is one message)."""
    assert dev.wait_received(engine.feedback.sent, 3.0)
    values = [m.value for m in dev.received if m.type == "control_change" and m.control == cc]
    return values[-1] if values else None


def test_unplugged_controller_eases_to_neutral_or_holds(nano):
    dev, queue, src, engine = nano
    engine.use(parse_mapping('device = "nanokontrol2"\n'
                             '[[map]]\ncontrol = "fader1"\ntarget = "jaw_open"\non_lost = "neutral"\nease = 0.2\n'
                             '[[map]]\ncontrol = "fader2"\ntarget = "mentalis"\n', "x.toml", engine.state.space))
    dev.send(mido.Message("control_change", control=0, value=127), mido.Message("control_change", control=1, value=127))
    settle(engine, collect(queue, 2), 0.0, 0.2)
    assert engine.state.get("jaw_open") == engine.state.get("mentalis") == 1.0
    dev.unplug()
    assert src.wait_until(lambda: src.device_status().get(dev.name) == "lost", 3.0)
    settle(engine, [], 1.0, 1.0)
    assert engine.state.get("jaw_open") == 0.0 and engine.state.get("mentalis") == 1.0
