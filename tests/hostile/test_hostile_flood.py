"""Junk costs its reader, not the frame: a reader fed only junk drops to a small CPU budget, the
first good event gives the full one back, and what the kernel drops meanwhile is counted.

Counted, never timed (speed is scripts/flood_live.py's): the duty a reader keeps to, its junk
spells, and the OSC socket's drops as the kernel reports them.
"""

import queue as queues
import socket
import sys

import pytest
from pythonosc.udp_client import SimpleUDPClient

from puppeteer.inputs.events import ControlEvent, EventQueue
from puppeteer.inputs.osc.server import OscSource
from puppeteer.inputs.serial.adapter import SerialSource
from puppeteer.inputs.serial.profile import get
from puppeteer.inputs.serial.simulator import SliderBoxSimulator
from puppeteer.inputs.source import InputSource


class Scripted(InputSource):
    """A device whose reads are handed in by the test: 'junk' (counted in bad), or a number of
    good events delivered at once (a fader sweep in one packet)."""

    def __init__(self):
        super().__init__("scripted", EventQueue())
        self.script: queues.Queue = queues.Queue()
        self.reads = 0

    def _open(self):
        pass

    def _read(self, timeout):
        try:
            what = self.script.get(timeout=timeout)
        except queues.Empty:
            return []
        self.reads += 1
        self._notify()
        if what == "junk":
            self.bad["junk"] += 1
            return []
        return [ControlEvent("scripted", "fader", i / what, i / what, 0.0) for i in range(what)]


def test_only_junk_shrinks_the_budget_and_a_good_burst_restores_it_whole():
    src = Scripted()
    with src:
        for _ in range(src.junk_reads - 1):
            src.script.put("junk")
        assert src.wait_until(lambda: src.reads == src.junk_reads - 1, 5.0)
        assert not src.junk_only and src.duty == src.max_duty      # a few bad reads are not a flood
        src.script.put("junk")
        assert src.wait_until(lambda: src.junk_only, 5.0)
        assert src.duty == src.junk_duty < src.max_duty and src.junk_spells == 1
        src.script.put(500)                                         # a sweep arrives mid-flood
        assert src.wait_until(lambda: not src.junk_only, 5.0)
        assert src.duty == src.max_duty
    events = src.queue.drain()
    assert [e.value for e in events] == [i / 500 for i in range(500)]   # complete and in order
    assert src.events == 500 and src.bad["junk"] == src.junk_reads


def test_quiet_reads_neither_start_nor_end_a_junk_spell():
    src = Scripted()
    with src:
        for _ in range(src.junk_reads):
            src.script.put("junk")
        assert src.wait_until(lambda: src.junk_only, 5.0)
        reads = src.reads
        # the reader keeps timing out with nothing to read: still junk-only, no new spell
        assert not src.wait_until(lambda: not src.junk_only, 0.2)
        assert src.reads == reads and src.junk_spells == 1


def test_an_osc_port_fed_only_junk_reads_it_on_the_small_budget_and_a_message_ends_that():
    queue = EventQueue()
    src = OscSource(queue, port=0)
    with src:
        assert src.bound.wait(2.0)
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for _ in range(200):                   # one datagram a read, until the reader gives up on it
            sock.sendto(b"\x07junk that is not OSC", src.address)
            if src.wait_until(lambda: src.junk_only, 0.05):
                break
        assert src.junk_only and src.junk_spells == 1 and src.bad["malformed"] >= src.junk_reads
        SimpleUDPClient(*src.address).send_message("/1/fader1", 0.25)
        assert src.wait_until(lambda: not src.junk_only, 2.0)
        sock.close()
    assert [(e.control, e.value) for e in queue.drain()] == [("/1/fader1", 0.25)]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="SO_RXQ_OVFL is Linux's")
def test_datagrams_the_kernel_drops_are_counted_so_every_datagram_is_accounted_for():
    queue = EventQueue()
    src = OscSource(queue, port=0)
    src._open()                               # the adapter's own open and read, without its thread
    try:
        src._sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)   # room for a few only
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sent = 300
        for i in range(sent):
            sock.sendto(b"\x07junk %d" % i, src.address)
        read = -1
        while read != src.intake["datagrams"]:           # until a read finds nothing more
            read = src.intake["datagrams"]
            src._read(0.05)
        assert 0 < read < sent                # most did not fit the buffer
        SimpleUDPClient(*src.address).send_message("/1/fader1", 0.5)   # carries the drop count
        events = []
        for _ in range(20):
            events += src._read(0.1)
            if events:
                break
        sock.close()
    finally:
        src._close()
    assert [e.value for e in events] == [0.5]
    assert src.bad["overflow"] == sent - read
    assert src.intake["datagrams"] + src.bad["overflow"] == sent + 1
    assert src.bad["malformed"] == read


def test_a_serial_box_sending_only_junk_is_read_on_the_small_budget_until_a_frame_comes():
    queue = EventQueue()
    with SliderBoxSimulator(pattern=None) as box:
        src = SerialSource(queue, box.path, get("sliderbox8"))
        with src:
            assert src.wait_status("connected")
            for _ in range(200):               # junk in pieces the reader takes one at a time
                box.write(b"\x13\x37 no sync byte in here \xff" * 8)
                if src.wait_until(lambda: src.junk_only, 0.05):
                    break
            assert src.junk_only and src.junk_spells == 1 and src.bad["garbage_bytes"] > 0
            box.send([0.5] * 8)
            assert src.wait_until(lambda: not src.junk_only, 2.0)
    values = {e.control: e.value for e in queue.drain()}
    assert values == {str(i): pytest.approx(round(0.5 * 1023) / 1023) for i in range(8)}
    assert src.intake["changed"] == 1 and src.intake["bytes"] == src.bad["garbage_bytes"] + 19
