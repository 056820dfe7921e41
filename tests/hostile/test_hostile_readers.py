"""Every adapter's reader thread survives its parser raising something nobody foresaw.

The fault is injected where the adapter hands bytes or messages to its parser, so the real
thread, open and reconnect code run. The source must say "lost" with the reason (what the
overlay shows), count it, log the traceback, and come back once the parser works again.
"""

import logging
from pathlib import Path

import mido
from pythonosc.udp_client import SimpleUDPClient

from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.hid.adapter import HidSource
from puppeteer.inputs.hid.pad import PadModel
from puppeteer.inputs.hid.replay import ReplayBackend
from puppeteer.inputs.midi import backend
from puppeteer.inputs.midi.decode import MidiDecoder
from puppeteer.inputs.midi.source import MidiSource
from puppeteer.inputs.osc.server import OscSource
from puppeteer.inputs.serial.adapter import SerialSource
from puppeteer.inputs.serial.framed import FramedPacketizer
from puppeteer.inputs.serial.profile import get
from puppeteer.inputs.serial.simulator import SliderBoxSimulator

DATA = Path(__file__).parent.parent / "data" / "hid"


class Breaker:
    """Wraps a method so that it raises ``ZeroDivisionError`` while ``armed``."""

    def __init__(self, monkeypatch, cls, name):
        self.armed, original = True, getattr(cls, name)

        def broken(inner_self, *args, **kwargs):
            if self.armed:
                raise ZeroDivisionError("float division by zero")
            return original(inner_self, *args, **kwargs)

        monkeypatch.setattr(cls, name, broken)


def assert_lost_then_recovers(src, breaker, caplog, poke=lambda: None):
    assert src.wait_until(lambda: (poke(), src.status == "lost")[1], 3.0), src.status
    assert "reader failed: ZeroDivisionError: float division by zero" in src.message
    assert src.bad["reader_error"] >= 1 and src.alive
    assert any("reader failed" in r.getMessage() and r.exc_info for r in caplog.records)
    breaker.armed = False
    assert src.wait_until(lambda: src.status == "connected", 3.0)


def test_serial_reader_survives_its_packetizer_raising(monkeypatch, caplog):
    caplog.set_level(logging.ERROR)
    breaker = Breaker(monkeypatch, FramedPacketizer, "feed")
    with SliderBoxSimulator(pattern=None) as box:
        src = SerialSource(EventQueue(), box.path, get("sliderbox8"))
        src.reconnect_interval = 0.01
        with src:
            assert_lost_then_recovers(src, breaker, caplog, poke=lambda: box.send([0.5] * 8))


def test_hid_reader_survives_its_report_decoder_raising(monkeypatch, caplog):
    caplog.set_level(logging.ERROR)
    breaker = Breaker(monkeypatch, PadModel, "feed")
    backend_ = ReplayBackend(DATA / "dualshock4.txt", speed=0, loop=True)
    src = HidSource(EventQueue(), "054c:09cc", backend=backend_)
    src.reconnect_interval = 0.01
    with src:
        assert_lost_then_recovers(src, breaker, caplog)


def test_osc_reader_survives_its_datagram_parser_raising(monkeypatch, caplog):
    caplog.set_level(logging.ERROR)
    breaker = Breaker(monkeypatch, OscSource, "events_from")
    src = OscSource(EventQueue(), port=0)
    src.reconnect_interval = 0.01
    with src:
        assert src.bound.wait(2.0)
        port = src.address[1]
        client = SimpleUDPClient("127.0.0.1", port)
        assert_lost_then_recovers(src, breaker, caplog, poke=lambda: client.send_message("/x", 0.5))


def test_midi_reader_survives_its_decoder_raising(sim, monkeypatch, caplog):
    caplog.set_level(logging.ERROR)
    monkeypatch.setattr(MidiSource, "reconnect_interval", 0.02)
    breaker = Breaker(monkeypatch, MidiDecoder, "flush")
    sim.plug("nanoKONTROL2 (sim)")
    with MidiSource(EventQueue(), "nanokontrol2", backend_name=backend.SIM) as src:
        assert_lost_then_recovers(src, breaker, caplog)
    assert mido  # the simulated backend is mido's


def test_an_open_that_raises_something_unexpected_is_reported_and_retried(monkeypatch, caplog):
    caplog.set_level(logging.ERROR)
    breaker = Breaker(monkeypatch, OscSource, "_open")
    src = OscSource(EventQueue(), port=0)
    src.reconnect_interval = 0.01
    with src:
        assert src.wait_until(lambda: "open failed" in src.message, 3.0)
        assert src.status == "connecting" or src.status == "lost"
        assert "ZeroDivisionError" in src.message and src.alive
        breaker.armed = False
        assert src.wait_until(lambda: src.status == "connected", 3.0)


class Spinner:
    """An InputSource whose every read burns ``cpu`` seconds of CPU, as parsing a flood does."""

    @staticmethod
    def make(cpu):
        import time as _time

        from puppeteer.inputs.source import InputSource

        class Source(InputSource):
            reads = 0

            def _open(self):
                pass

            def _read(self, timeout):
                if not cpu:
                    self._stop.wait(timeout)       # a quiet device: the read blocks, costing nothing
                end = _time.thread_time() + cpu
                while _time.thread_time() < end:
                    pass
                self.reads += 1
                self._notify()
                return []
        return Source("spin", EventQueue())


def test_a_reader_busy_with_a_flood_pauses_and_a_quiet_one_never_does():
    busy, quiet = Spinner.make(0.004), Spinner.make(0.0)
    busy.max_duty, busy.burst = 0.05, 0.001      # a budget the first read already overspends
    with busy, quiet:
        assert busy.wait_until(lambda: busy.reads >= 3, 10.0)
        assert quiet.wait_until(lambda: quiet.reads >= 20, 10.0)
    assert busy.paused > 0.0 and quiet.paused == 0.0
