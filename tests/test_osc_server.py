"""OscSource over loopback UDP: events, the /puppeteer/ address space, malformed packets."""

import socket

import pytest
from hypothesis import given, settings, strategies as st
from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
from pythonosc.osc_message_builder import OscMessageBuilder
from pythonosc.udp_client import SimpleUDPClient

from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.osc.addresses import direct_target
from puppeteer.inputs.osc.packet import parse_datagram
from puppeteer.inputs.osc.server import OscSource


def message(address, *args):
    b = OscMessageBuilder(address)
    for a in args:
        b.add_arg(a)
    return b.build()


@pytest.fixture
def server():
    queue = EventQueue()
    src = OscSource(queue, port=0)  # any free port, on 127.0.0.1
    with src:
        assert src.bound.wait(2.0)
        yield src, queue, SimpleUDPClient(*src.address)


def collect(queue, count, timeout=2.0):
    events = []
    while len(events) < count and queue.wait(timeout):
        events.extend(queue.drain())
    return events


def test_binds_to_loopback_by_default(server):
    src, _, _ = server
    assert src.address[0] == "127.0.0.1" and src.address[1] > 0


def test_free_addresses_and_multi_argument_messages(server):
    src, queue, client = server
    client.send_message("/1/fader3", 0.75)
    client.send_message("/1/xy1", [0.2, 0.9])
    client.send_message("/1/toggle1", True)
    events = {e.control: e for e in collect(queue, 4)}
    assert events["/1/fader3"].value == 0.75 and events["/1/fader3"].kind == "osc"
    assert (events["/1/xy1#0"].value, events["/1/xy1#1"].value) == pytest.approx((0.2, 0.9))
    assert events["/1/toggle1"].kind == "button" and events["/1/toggle1"].velocity == 1.0


def test_bundles_carry_several_messages(server):
    _, queue, client = server
    bundle = OscBundleBuilder(IMMEDIATELY)
    bundle.add_content(message("/puppeteer/jaw", 0.4))
    bundle.add_content(message("/puppeteer/gaze", -0.5, 0.5))
    client.send(bundle.build())
    events = collect(queue, 3)
    assert [e.control for e in events] == ["/puppeteer/jaw", "/puppeteer/gaze#0", "/puppeteer/gaze#1"]
    assert [e.value for e in events] == pytest.approx([0.4, 0.25, 0.75])  # gaze -1..1 -> 0..1


def test_malformed_and_non_numeric_packets_are_dropped_and_counted(server):
    src, queue, client = server
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for junk in (b"", b"hello", b"/x\0\0,Q\0\0", b"#bundle\0" + b"\0" * 8 + b"\0\0\0\x09abc",
                 message("/a", 1.0).dgram[:-2]):
        sock.sendto(junk, src.address)
    client.send_message("/label", "just text")
    client.send_message("/1/fader1", float("nan"))
    client.send_message("/1/fader2", 0.5)   # a good one after all that
    events = collect(queue, 1)
    assert [e.control for e in events] == ["/1/fader2"]
    assert src.bad["malformed"] >= 4 and src.bad["non_numeric"] == 2
    assert src.status == "connected"


def test_a_busy_port_gives_one_line():
    blocker = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    blocker.bind(("127.0.0.1", 0))
    src = OscSource(EventQueue(), port=blocker.getsockname()[1])
    src.reconnect_interval = 0.01
    with src:
        assert src.wait_message()
        assert src.message.startswith(f"cannot listen for OSC on 127.0.0.1:{blocker.getsockname()[1]}")
    blocker.close()


@pytest.mark.parametrize("control, raw, expected", [
    ("/puppeteer/muscle/zygomatic_major_left", 0.8, ("zygomatic_major_left", 0.8)),
    ("/puppeteer/control/blink", 2.0, ("blink", 1.0)),
    ("/puppeteer/au/12", 0.5, ("au:AU12", 0.5)),
    ("/puppeteer/au/AU4", 0.5, ("au:AU4", 0.5)),
    ("/puppeteer/expression/surprise", 0.3, ("expression:surprise", 0.3)),
    ("/puppeteer/jaw", -1.0, ("jaw_open", 0.0)),
    ("/puppeteer/gaze#0", -0.5, ("gaze_x", -0.5)),
    ("/puppeteer/gaze/y", 3.0, ("gaze_y", 1.0)),
    ("/puppeteer/au/twelve", 0.5, None),
    ("/puppeteer/muscle/a/b", 0.5, None),
    ("/1/fader1", 0.5, None),
])
def test_direct_targets(control, raw, expected):
    assert direct_target(control, raw) == expected


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=120))
def test_fuzz_datagrams_never_raise(data):
    src = OscSource(EventQueue())
    for e in src.events_from(data):
        assert 0.0 <= e.value <= 1.0


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 200), st.integers(0, 255)), min_size=1, max_size=4))
def test_fuzz_mutated_messages_parse_or_are_rejected(edits):
    data = bytearray(message("/puppeteer/gaze", 0.5, -0.25).dgram)
    for pos, value in edits:
        data[pos % len(data)] = value
    result = parse_datagram(bytes(data))
    assert result is None or all(isinstance(a, str) for a, _ in result)
