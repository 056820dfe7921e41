"""The MIDI adapter over the simulated backend: reading, hot-plug, feedback, a failing backend,
and the one-line message when there is no MIDI subsystem."""

import mido
import pytest

from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.midi import backend
from puppeteer.inputs.midi.source import MidiSource
from puppeteer.inputs.source import DeviceLost, DeviceUnavailable


@pytest.fixture
def fast(monkeypatch):
    monkeypatch.setattr(MidiSource, "rescan_interval", 0.02)
    monkeypatch.setattr(MidiSource, "reconnect_interval", 0.02)


def test_reads_a_simulated_device_on_its_own_thread(sim, fast):
    dev = sim.plug("nanoKONTROL2 (sim)")
    queue = EventQueue()
    with MidiSource(queue, "nanokontrol2", backend_name=backend.SIM) as src:
        assert src.wait_until(lambda: src.status == "connected", 3.0)
        dev.send(mido.Message("control_change", channel=0, control=0, value=90))
        assert queue.wait(2.0)
        (ev,) = queue.drain()
    assert (ev.device, ev.control, ev.raw) == (dev.name, "cc:1:0", 90)
    assert src.device_status() == {dev.name: "closed"}


def test_selector_picks_only_matching_ports(sim):
    sim.plug("MIDI Mix (sim)")
    sim.plug("X-TOUCH MINI (sim)")
    src = MidiSource(EventQueue(), "midimix", backend_name=backend.SIM)
    src._open()
    assert list(src.device_status()) == ["MIDI Mix (sim)"]
    src._close()


def test_no_matching_port_is_unavailable_with_the_ports_seen(sim):
    sim.plug("Some Synth")
    src = MidiSource(EventQueue(), "nanokontrol2", backend_name=backend.SIM)
    with pytest.raises(DeviceUnavailable, match="Some Synth"):
        src._open()


def test_unplug_marks_lost_and_replug_reconnects(sim, fast):
    dev = sim.plug("nanoKONTROL2 (sim)")
    queue = EventQueue()
    with MidiSource(queue, "nanoKONTROL2", backend_name=backend.SIM) as src:
        assert src.wait_until(lambda: src.status == "connected", 3.0)
        dev.unplug()
        assert src.wait_until(lambda: src.status == "lost", 3.0)
        assert src.device_status()[dev.name] == "lost" and src.losses == 1
        dev.plug()
        assert src.wait_until(lambda: src.status == "connected", 3.0)
        dev.send(mido.Message("control_change", channel=0, control=1, value=5))
        assert queue.wait(2.0) and queue.drain()[-1].raw == 5


def test_one_of_two_ports_lost_and_a_new_one_appearing(sim, fast):
    a = sim.plug("nanoKONTROL2 A")
    queue = EventQueue()
    with MidiSource(queue, "nanoKONTROL2", backend_name=backend.SIM) as src:
        assert src.wait_until(lambda: src.device_status().get(a.name) == "connected", 3.0)
        b = sim.plug("nanoKONTROL2 B")
        assert src.wait_until(lambda: src.device_status().get(b.name) == "connected", 3.0)
        a.unplug()
        assert src.wait_until(lambda: src.device_status().get(a.name) == "lost", 3.0)
        assert src.status == "connected"        # the source lives on through the other port
        b.send(mido.Message("note_on", channel=0, note=1, velocity=1))
        assert queue.wait(2.0) and queue.drain()[-1].device == b.name


def test_feedback_reaches_the_device_and_a_gone_output_is_counted(sim, fast):
    dev = sim.plug("nanoKONTROL2 (sim)")
    with MidiSource(EventQueue(), "nanoKONTROL2", backend_name=backend.SIM) as src:
        assert src.wait_until(lambda: src.status == "connected", 3.0)
        assert src.send_feedback(dev.name, "cc:1:16", 0.5)
        assert dev.wait_received(1)
        msg = dev.received[0]
        assert (msg.control, msg.value) == (16, round(0.5 * 127))
        # the solo buttons are LEDs: on/off, not a level
        src.send_feedback(dev.name, "cc:1:32", 0.9)
        assert dev.wait_received(2) and dev.received[1].value == 127
        dev.plugged = False                      # output fails before the rescan notices
        src.send_feedback(dev.name, "cc:1:16", 0.1)
        assert src.wait_until(lambda: src.bad["feedback_failed"] == 1, 3.0)


def test_failing_backend_marks_the_source_lost_and_recovers(sim, fast, monkeypatch):
    dev = sim.plug("nanoKONTROL2 (sim)")
    with MidiSource(EventQueue(), "nanoKONTROL2", backend_name=backend.SIM) as src:
        assert src.wait_until(lambda: src.status == "connected", 3.0)
        real = sim.get_devices

        def broken(**_kw):
            raise OSError("sequencer went away")
        monkeypatch.setattr(sim, "get_devices", broken)
        assert src.wait_until(lambda: src.status == "lost", 3.0)
        assert "sequencer went away" in src.message and src.alive
        monkeypatch.setattr(sim, "get_devices", real)
        assert src.wait_until(lambda: src.status == "connected", 3.0)
    assert dev.plugged


def test_rescan_raising_is_device_lost(sim, monkeypatch):
    sim.plug("nanoKONTROL2 (sim)")
    src = MidiSource(EventQueue(), "", backend_name=backend.SIM)
    src._open()
    monkeypatch.setattr(sim, "get_devices", lambda **kw: (_ for _ in ()).throw(RuntimeError("boom")))
    with pytest.raises(DeviceLost, match="boom"):
        src._rescan()


def test_no_alsa_sequencer_is_one_clear_line(monkeypatch):
    monkeypatch.setattr(backend, "ALSA_SEQ", "/nonexistent/snd/seq")
    monkeypatch.setattr(backend.sys, "platform", "linux")
    with pytest.raises(backend.MidiUnavailable) as exc:
        backend.input_names(backend.RTMIDI)
    line = str(exc.value)
    assert "\n" not in line and "no ALSA sequencer" in line and "/nonexistent/snd/seq" in line
    src = MidiSource(EventQueue(), "", backend_name=backend.RTMIDI)
    with pytest.raises(DeviceUnavailable, match="no ALSA sequencer"):
        src._open()


def test_a_real_rtmidi_failure_becomes_one_line(monkeypatch):
    """With the sequencer check passed, rtmidi itself failing is still one line, not a traceback."""
    monkeypatch.setattr(backend, "problem", lambda name=None: None)

    class Broken:
        name = "broken"

        def get_input_names(self):
            raise RuntimeError("MidiInAlsa::initialize: error creating ALSA sequencer client object.\nmore")
    monkeypatch.setattr(backend, "get", lambda name=None: Broken())
    with pytest.raises(backend.MidiUnavailable) as exc:
        backend.input_names()
    assert str(exc.value) == ("MIDI: listing inputs failed (broken): "
                              "MidiInAlsa::initialize: error creating ALSA sequencer client object.")
