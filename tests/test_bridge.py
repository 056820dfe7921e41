"""Outputs: the face over VMC and OSC to a python-osc server on 127.0.0.1, from the live app and
from the command line; URLs, pacing, and a receiver that is not there."""

from __future__ import annotations

import math
import socket
import threading

import numpy as np
import pytest
from pythonosc.dispatcher import Dispatcher
from pythonosc.osc_bundle import OscBundle
from pythonosc.osc_server import BlockingOSCUDPServer

from puppeteer.bridge.open import open_output
from puppeteer.bridge.sender import UdpSender
from puppeteer.bridge.urls import parse_output
from puppeteer.bridge.vmc import head_quaternion
from puppeteer.errors import UserError
from puppeteer.face.arkit import ARKIT_SHAPES, arkit_weights
from puppeteer.inputs.osc.addresses import direct_target
from tests.live_support import make_app, write_show


class Receiver:
    """A python-osc server on an ephemeral 127.0.0.1 port, grouping messages into the bundles
    they came in (a VMC bundle starts with /VMC/Ext/OK; an osc-out bundle is cut by the test)."""

    def __init__(self) -> None:
        self.messages: list[tuple[str, tuple]] = []
        self.lock = threading.Lock()
        dispatcher = Dispatcher()
        dispatcher.set_default_handler(self._got)
        self.server = BlockingOSCUDPServer(("127.0.0.1", 0), dispatcher)
        self.port = self.server.server_address[1]
        self.thread = threading.Thread(target=self.server.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True)
        self.thread.start()

    def _got(self, address, *args) -> None:
        with self.lock:
            self.messages.append((address, args))

    def bundles(self) -> list[list[tuple[str, tuple]]]:
        with self.lock:
            messages = list(self.messages)
        out: list[list] = []
        for m in messages:
            if m[0] == "/VMC/Ext/OK":
                out.append([])
            if out:
                out[-1].append(m)
        return out

    def wait_for(self, count: int, timeout: float = 5.0) -> None:
        import time
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                if len(self.messages) >= count:
                    return
            time.sleep(0.01)

    def close(self) -> None:
        self.server.shutdown()
        self.server.server_close()


@pytest.fixture
def receiver():
    r = Receiver()
    yield r
    r.close()


def free_port() -> int:
    """A 127.0.0.1 UDP port nobody listens on (bound once, then released)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Frame:
    def __init__(self, state, time):
        self.state, self.time = state, time


def blend(bundle) -> dict[str, float]:
    return {args[0]: args[1] for address, args in bundle if address == "/VMC/Ext/Blend/Val"}


# -- URLs ------------------------------------------------------------------------------------
@pytest.mark.parametrize("url, host, port", [
    ("vmc:", "127.0.0.1", 39539), ("vmc:39540", "127.0.0.1", 39540), ("vmc:studio.local", "studio.local", 39539),
    ("vmc:10.0.0.2:3000", "10.0.0.2", 3000), ("vmc:[::1]:39539", "::1", 39539), ("osc-out:", "127.0.0.1", 9001),
    ("osc-out:127.0.0.1:9100?rate=30", "127.0.0.1", 9100),
])
def test_output_urls_default_to_loopback(url, host, port):
    spec = parse_output(url)
    assert (spec.host, spec.port) == (host, port)


@pytest.mark.parametrize("url, words", [
    ("vmx:1", "unknown output kind 'vmx'; valid: vmc:"),
    ("vmc:1?colour=2", "unknown option 'colour' in 'vmc:1?colour=2'; valid: presets, rate"),
    ("vmc:1?rate=2&rate=3", "option 'rate' given twice"),
    ("vmc:host:port", "port 'port' is not a number in 1..65535"),
    ("vmc:70000", "not a number in 1..65535"),
    ("vmc:?rate=0", "bad value '0' for option 'rate'"),
    ("vmc:?presets=maybe", "expected 1 or 0"),
    ("osc-out:?presets=1", "unknown option 'presets'"),
    ("vmc:::1", "IPv6 host in brackets"),
])
def test_bad_output_urls_are_one_line_errors(url, words):
    with pytest.raises(UserError, match=words.replace("?", r"\?")):
        parse_output(url)


# -- what is sent ------------------------------------------------------------------------------
def test_a_vmc_bundle_is_the_52_shapes_the_head_and_apply(state):
    state.set("jaw_open", 0.6)
    state.set("gaze_x", -0.5)
    out = open_output("vmc:127.0.0.1:9?presets=1", state.space)
    try:
        bundle = OscBundle(out.encode(state, 1.5))
        messages = [(m.address, tuple(m.params)) for m in bundle]
    finally:
        out.close()
    assert messages[0] == ("/VMC/Ext/OK", (1,))
    assert messages[1][0] == "/VMC/Ext/T" and messages[1][1][0] == pytest.approx(1.5)
    names = [args[0] for address, args in messages if address == "/VMC/Ext/Blend/Val"]
    assert names[:52] == list(ARKIT_SHAPES)
    assert {"Blink", "A", "I", "U", "E", "O", "Joy", "Angry", "Sorrow", "Fun"} <= set(names[52:])
    values = blend(messages)
    weights = arkit_weights(state)
    assert [values[n] for n in ARKIT_SHAPES] == pytest.approx(list(weights), abs=1e-6)
    assert values["jawOpen"] == pytest.approx(0.6) and values["A"] == pytest.approx(0.6)
    head = [args for address, args in messages if address == "/VMC/Ext/Bone/Pos"]
    assert head[0][0] == "Head" and head[0][4:] == pytest.approx((0, 0, 0, 1))
    assert messages[-1] == ("/VMC/Ext/Blend/Apply", ())


def rotate(q, v):
    x, y, z, w = q
    u = np.array([x, y, z])
    v = np.asarray(v, float)
    return 2 * np.dot(u, v) * u + (w * w - np.dot(u, u)) * v + 2 * w * np.cross(u, v)


def test_head_pose_in_unity_axes():
    # the avatar faces +z, its left is -x (Unity: left-handed, y up); cross() above is the
    # right-handed formula, so a left-handed rotation is checked through its mirrored axis
    a = math.radians(30)
    fwd = rotate(head_quaternion(a, 0, 0), (0, 0, 1))      # turned to the subject's left
    assert fwd[1] == pytest.approx(0, abs=1e-9) and abs(fwd[0]) == pytest.approx(math.sin(a))
    q = head_quaternion(a, 0, 0)
    assert q[1] < 0 and q[0] == q[2] == 0                  # about -y: Unity's yaw to the left
    q = head_quaternion(0, a, 0)
    assert q[0] < 0 and q[1] == q[2] == 0                  # nod up: about -x
    q = head_quaternion(0, 0, a)
    assert q[2] > 0 and q[0] == q[1] == 0                  # top to the subject's left: about +z
    q = head_quaternion(0.3, -0.2, 0.1)
    assert sum(c * c for c in q) == pytest.approx(1.0)


def test_osc_out_mirrors_the_osc_input_address_space(state, receiver):
    state.set("zygomatic_major_left", 0.7)
    state.set("gaze_y", -0.25)
    state.set("au:AU26", 1.0)                              # jaw drop: jaw_open 0.45 after the AU layer
    out = open_output(f"osc-out:127.0.0.1:{receiver.port}", state.space)
    try:
        out.on_frame(Frame(state, 0.0))
        receiver.wait_for(len(state.space.controls) + 52)
    finally:
        out.close()
    got = dict(receiver.messages)
    assert len(got) == len(state.space.controls) + 52
    driven = {}
    for address, args in got.items():
        if address.startswith("/puppeteer/arkit/"):
            continue
        target = direct_target(address, args[0])           # what puppeteer's OSC input makes of it
        assert target is not None, address
        driven[target[0]] = target[1]
    assert driven["zygomatic_major_left"] == pytest.approx(0.7)
    assert driven["gaze_y"] == pytest.approx(-0.25)
    assert driven["jaw_open"] == pytest.approx(0.45)
    assert got["/puppeteer/arkit/mouthSmileLeft"][0] == pytest.approx(0.7)
    assert got["/puppeteer/arkit/jawOpen"][0] == pytest.approx(0.45)


def test_rate_sends_at_most_n_bundles_a_second(state):
    out = open_output(f"vmc:127.0.0.1:{free_port()}?rate=20", state.space)
    try:
        for i in range(120):                               # 2 s at 60 fps
            out.on_frame(Frame(state, i / 60))
    finally:
        out.close()
    assert out.bundles == 40


def test_nobody_listening_is_said_once_and_costs_no_error(state):
    said = []
    out = open_output(f"vmc:127.0.0.1:{free_port()}", state.space, say=lambda text, level: said.append((text, level)))
    try:
        for i in range(50):
            out.on_frame(Frame(state, i / 60))
    finally:
        out.close()
    assert out.bundles == 50 and out.sender.dropped > 0
    assert len(said) == 1 and "nothing is listening" in said[0][0] and said[0][1] == "warning"


def test_a_host_that_does_not_resolve_is_a_user_error():
    with pytest.raises(UserError, match="cannot resolve host"):
        UdpSender("no-such-host.invalid", 39539, "output vmc:no-such-host.invalid:39539")


# -- the live app and the command line -----------------------------------------------------
SCRIPT = ["0.0 fader1 0.0", "0.3 fader1 0.8"]              # fader1 -> zygomatic_major, both sides
# (the only control that moves: its events carry the device's own address, cc:1:0)


def test_live_app_sends_every_frame_and_a_fader_move_in_its_own_frame(gl_ctx, tmp_path, sim, receiver):
    show = write_show(tmp_path, SCRIPT, f'\n[[output]]\nurl = "vmc:127.0.0.1:{receiver.port}"\n')
    app = make_app(show, gl_ctx)
    drained: list[tuple[float, bool]] = []
    app.loop.hooks.insert(0, type("Seen", (), {
        "on_frame": lambda self, f: drained.append((f.time, any(e.value > 0.5 for e in f.events))),
        "close": lambda self: None})())
    try:
        assert app.devices.wait_connected(5.0) == []
        import time
        deadline = time.monotonic() + 10
        while not any(moved for _, moved in drained) and time.monotonic() < deadline:
            app.loop.step()
        for _ in range(3):
            app.loop.step()
        frames = len(drained)
        receiver.wait_for(frames * 56)
    finally:
        app.close()
        app.surface.close()
    bundles = receiver.bundles()
    assert len(bundles) == frames
    for b in bundles:
        assert [args[0] for a, args in b if a == "/VMC/Ext/Blend/Val"] == list(ARKIT_SHAPES)
        assert b[-1][0] == "/VMC/Ext/Blend/Apply"
    moved_at = next(t for t, moved in drained if moved)
    first = next(b for b in bundles if blend(b)["mouthSmileLeft"] > 0.5)
    t = next(args[0] for a, args in first if a == "/VMC/Ext/T")
    assert t == pytest.approx(moved_at, abs=1e-5)          # the very frame that drained the move
    assert blend(first)["mouthSmileLeft"] == pytest.approx(0.8, abs=0.01)
    assert blend(first)["mouthSmileRight"] == pytest.approx(0.8, abs=0.01)


def test_live_command_offscreen_with_output(tmp_path, sim, receiver, capsys):
    from puppeteer.cli.main import main
    show = write_show(tmp_path, SCRIPT)
    assert main(["live", "--config", str(show), "--offscreen", "--frames", "12", "--size", "160x90",
                 "--msaa", "0", "--output", f"vmc:127.0.0.1:{receiver.port}"]) == 0
    receiver.wait_for(12 * 56)
    bundles = receiver.bundles()
    assert len(bundles) == 12
    assert all(len(blend(b)) == 52 and b[-1][0] == "/VMC/Ext/Blend/Apply" for b in bundles)


def test_a_bad_output_in_a_show_names_the_line(tmp_path):
    from puppeteer.app.show import load_show
    show = write_show(tmp_path, [], '\n[[output]]\nurl = "vmc:1?sped=3"\n')
    with pytest.raises(UserError, match=r"show.toml:\d+.*unknown option 'sped'"):
        load_show(show)


def test_play_sends_the_take_as_it_plays(receiver, capsys):
    """Playback goes through the same frame hooks: each played frame's 52 weights are the take's."""
    from pathlib import Path

    from puppeteer.cli.main import main
    from puppeteer.takes.load import load_any
    clip = Path(__file__).parent / "data" / "livelink" / "S07-001-head.csv"
    assert main(["play", str(clip), "--offscreen", "--size", "160x120", "--samples", "0", "--fps", "30",
                 "--frames", "6", "--no-overlay", "--no-panel", "--output", f"vmc:127.0.0.1:{receiver.port}"]) == 0
    receiver.wait_for(6 * 56)
    bundles = receiver.bundles()
    assert len(bundles) == 6
    take = load_any(clip)
    for i, b in enumerate(bundles):          # 30 fps playback of a 30 fps take: frame i is row i
        expected = arkit_weights(take.state(i))
        got = blend(b)
        assert [got[n] for n in ARKIT_SHAPES] == pytest.approx(list(expected), abs=1e-4)


def test_editing_the_shows_outputs_replaces_them_between_frames(gl_ctx, tmp_path, sim, receiver):
    show = write_show(tmp_path, [], f'\n[[output]]\nurl = "osc-out:127.0.0.1:{free_port()}"\n')
    app = make_app(show, gl_ctx)
    try:
        app.loop.step()
        first = app.outputs[0]
        show.write_text(show.read_text().replace(f"osc-out:127.0.0.1:{first.spec.port}",
                                                 f"vmc:127.0.0.1:{receiver.port}"))
        assert app.reload_show()
        assert first not in app.loop.hooks and len(app.outputs) == 1
        assert app.outputs[0].spec.scheme == "vmc" and app.outputs[0] in app.loop.hooks
        app.loop.step()
        receiver.wait_for(56)
        assert len(receiver.bundles()) == 1
        show.write_text(show.read_text().replace(f"vmc:127.0.0.1:{receiver.port}", "vmc:1?bad=1"))
        assert not app.reload_show()                         # a bad output keeps the running one
        assert app.outputs[0].spec.port == receiver.port and app.messages.has("show")
    finally:
        app.close()
        app.surface.close()
