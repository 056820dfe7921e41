"""Hot reload of a broken mapping or show file mid-show: the previous one keeps playing, the
overlay shows one line naming the file, and the fixed file is taken up again."""

import time

import pytest

from puppeteer import configfile
from puppeteer.inputs.events import ControlEvent
from tests.live_support import make_app, write_show

GARBAGE = {
    "truncated": lambda good: good[: good.index("=", len(good) // 2) + 1].encode(),
    "binary": lambda good: bytes(range(256)),
    "empty": lambda good: b"",
    "wrong type": lambda good: good.replace('control = "fader1"', "control = 1").encode(),
    "unknown key": lambda good: good.replace('control = "fader1"', 'control = "fader1"\nfadr = 2').encode(),
    "huge": lambda good: good.encode() + b"#" * configfile.MAX_BYTES,
    "not UTF-8": lambda good: b"# caf\xe9\n" + good.encode(),
}


@pytest.fixture
def app(gl_ctx, tmp_path, sim):
    app = make_app(write_show(tmp_path, []), gl_ctx)
    assert app.devices.wait_connected(5.0) == []
    yield app
    app.close()
    app.surface.close()


def move_fader1(app, value: float) -> None:
    device = app.devices.devices[0].source.device.name
    app.queue.put(ControlEvent(device, "cc:1:0", round(value * 127), value, time.monotonic()))
    app.loop.step()


def test_every_kind_of_broken_mapping_keeps_the_previous_one_playing(app, tmp_path):
    app.loop.step()
    mapping = tmp_path / "rig.toml"
    good = mapping.read_text()
    bindings = [b.spec.address for b in app.engine.bindings]
    for kind, broken in GARBAGE.items():
        mapping.write_bytes(broken(good))
        move_fader1(app, 0.25)                            # the reload happens between frames
        message = app.messages.get("mapping")
        assert message is not None and message.level == "error", kind
        assert message.text.startswith(f"{mapping}") and "\n" not in message.text, (kind, message.text)
        assert message.text.endswith("keeping the previous mapping"), (kind, message.text)
        assert [b.spec.address for b in app.engine.bindings] == bindings, kind
        move_fader1(app, 0.75)
        assert app.state.get("zygomatic_major_left") == pytest.approx(0.75, abs=0.01), kind
    mapping.write_text(good.replace('control = "fader1"', 'control = "fader2"'))
    app.loop.step()
    assert app.messages.get("mapping") is None
    assert "cc:1:1" in [b.spec.address for b in app.engine.bindings]


def test_every_kind_of_broken_show_keeps_the_previous_show(app, tmp_path):
    app.loop.step()
    show = tmp_path / "show.toml"
    good = show.read_text()
    for kind, broken in GARBAGE.items():
        if kind in ("wrong type", "unknown key"):
            data = good.replace('label = "sim faders"', "label = 3" if kind == "wrong type" else
                                'label = "sim faders"\nlabl = 1').encode()
        else:
            data = broken(good)
        show.write_bytes(data)
        app.loop.step()
        message = app.messages.get("show")
        assert message is not None and message.level == "error", kind
        assert message.text.startswith(f"{show}") and "\n" not in message.text, (kind, message.text)
        assert app.show.title == "test show" and app.presets.names() == ["smile"], kind
        move_fader1(app, 0.5)
        assert app.state.get("zygomatic_major_left") == pytest.approx(0.5, abs=0.01), kind
        move_fader1(app, 0.0)
    show.write_text(good.replace('title = "test show"', 'title = "fixed show"'))
    app.loop.step()
    assert app.messages.get("show") is None and app.show.title == "fixed show"
