"""The live app offscreen, end to end in one process: a simulated controller drives the face
through the real adapter and mapping, keys fire actions, the overlay and panel draw, hot reload
keeps the old show on a broken file, MIDI learn writes the mapping."""

import threading
import time

import numpy as np
import pytest

from puppeteer.inputs.events import ControlEvent
from puppeteer.render.window import WindowInput
from tests.live_support import SIZE, make_app, pixels, settle, write_show


@pytest.fixture
def app_factory(gl_ctx, tmp_path, sim):
    apps = []

    def make(script=None, extra=""):
        app = make_app(write_show(tmp_path, script, extra), gl_ctx)
        apps.append(app)
        assert app.devices.wait_connected(5.0) == []
        return app
    yield make
    for app in apps:
        app.close()
        app.surface.close()


def key(name, mods=frozenset()):
    return WindowInput("key", name, "press", mods)


def test_simulated_fader_drives_the_mapped_muscle(app_factory):
    app = app_factory(["0.0 fader1 1.0", "0.05 fader4 0.5"])
    settle(app, 2)
    assert app.state.get("zygomatic_major_left") == pytest.approx(1.0)
    assert app.state.get("jaw_open") == pytest.approx(0.5, abs=0.01)
    assert app.stats.summary().latency_events >= 2
    assert app.devices.rows()[0][:2] == ("sim faders", "connected")


def test_keys_fire_actions_and_quit_needs_two_presses(app_factory):
    app = app_factory([])
    app.loop.step()
    inject = app.surface.inject
    inject(key("p"))
    assert app.panel_visible
    app.presets.ease = 0.0
    inject(key("1"))                                     # the first preset
    app.loop.step()
    assert app.presets.active == "smile" and app.state.get("zygomatic_major_left") == pytest.approx(0.9)
    inject(key("0"))
    app.loop.step()
    assert app.state.as_dict() == {}
    inject(key("r"))
    assert app.record.available                          # the live app is given the take recorder
    assert app.record.recording and "recording" in app.messages.get("record").text
    for _ in range(3):
        app.loop.step()
    inject(key("r"))
    assert not app.record.recording and "take saved" in app.messages.get("record").text
    takes = list((app.show.record_folder).glob("*"))
    assert takes and takes[0].stat().st_size > 0 and app.show.record_folder.parent == app.show.path.parent
    inject(key("b"))
    app.loop.step()
    assert app.blink.count == 1
    inject(key("b", frozenset({"shift"})))
    expected = "automatic blinking" if app.blink.blinker is not None else "not available"
    assert expected in app.messages.get("blink").text
    inject(key("escape"))
    assert not app._quit and "press again" in app.messages.get("quit").text
    inject(key("escape"))
    assert app._quit


def test_overlay_and_panel_are_drawn_and_toggle(app_factory):
    app = app_factory([])
    app.overlay_visible = False
    app.loop.step()
    bare = pixels(app)
    app.surface.inject(key("o"))
    app.loop.step()
    with_overlay = pixels(app)
    changed = np.abs(with_overlay - bare).max(axis=2) > 30
    rows, cols = np.nonzero(changed)
    assert changed.sum() > 2000 and cols.mean() < SIZE[0] / 2 and rows.min() < 40   # top left
    app.surface.inject(key("o"))
    app.surface.inject(key("p"))
    app.loop.step()
    panel = np.abs(pixels(app) - bare).max(axis=2) > 30
    assert np.nonzero(panel)[1].mean() > SIZE[0] / 2                                  # right side


def test_panel_slider_and_learn_write_the_mapping(app_factory, tmp_path):
    app = app_factory([])
    app.loop.step()
    app.set_from_panel("mentalis", 0.7)
    app.loop.step()
    assert app.state.get("mentalis") == pytest.approx(0.7)
    app.learn("mentalis")
    assert "move a control for mentalis" in app.messages.get("learn").text
    device = app.devices.devices[0].source.device.name
    t = time.monotonic()
    for v in (0.0, 0.6):                                  # knob 6 travels more than the threshold
        app.queue.put(ControlEvent(device, "cc:1:21", round(v * 127), v, t))
    app.loop.step()
    assert app.learn_path == tmp_path / "rig.toml"       # the show's only (own) mapping file
    text = app.learn_path.read_text()
    assert 'control = "knob6"' in text and 'target = "mentalis"' in text
    assert "learned" in app.messages.get("learn").text
    app.queue.put(ControlEvent(device, "cc:1:21", 127, 1.0, time.monotonic()))
    app.loop.step()
    assert app.state.get("mentalis") == pytest.approx(1.0)


def test_hot_reload_keeps_the_old_show_on_a_broken_file_and_applies_the_fixed_one(app_factory, tmp_path):
    app = app_factory([])
    app.loop.step()
    show = tmp_path / "show.toml"
    good = show.read_text()
    show.write_text(good + "\n[presets.oops]\njaw_opn = 1\n")
    app.loop.step()
    message = app.messages.get("show")
    assert message is not None and message.level == "error"
    assert f"{show}:" in message.text and "jaw_opn" in message.text and "keeping the previous show" in message.text
    assert app.presets.names() == ["smile"]
    app.loop.step()
    assert app.messages.get("show") is not None                           # stays until fixed
    show.write_text(good + "\n[presets.wide]\njaw_open = 1\n")
    app.loop.step()
    assert app.messages.get("show") is None
    assert app.presets.names() == ["smile", "wide"] and app.keys.action_for("2") == "preset:wide"
    assert app.devices.devices[0].source.status == "connected"            # same URL: kept running


def test_broken_mapping_keeps_playing_the_old_one(app_factory, tmp_path):
    app = app_factory([])
    app.loop.step()
    (tmp_path / "rig.toml").write_text('[[map]]\ncontrol = "fader1"\ntarget = "zygomatic_majr_left"\n')
    app.loop.step()
    assert "zygomatic_majr_left" in app.messages.get("mapping").text
    assert len(app.engine.bindings) == 3


def _step_until_loaded(app):
    """A frame notices the edit and starts the load; the load ends; the next frame applies it."""
    app.loop.step()
    assert app.loader.wait(5.0)
    app.loop.step()


def test_a_live_app_loads_edited_files_off_the_frame_and_applies_them_between_frames(app_factory, tmp_path):
    app = app_factory([])
    app.reload_in_background = True
    app.loop.step()
    rig = tmp_path / "rig.toml"
    good = rig.read_text()
    rig.write_text('[[map]]\ncontrol = "fader1"\ntarget = "zygomatic_majr_left"\n')
    _step_until_loaded(app)
    assert "zygomatic_majr_left" in app.messages.get("mapping").text and len(app.engine.bindings) == 3
    rig.write_text(good.replace('target = "jaw_open"', 'target = "mentalis"'))
    _step_until_loaded(app)
    assert app.messages.get("mapping") is None and app.messages.get("reload").text == "mapping reloaded"
    assert any(t == "mentalis" for b in app.engine.bindings for t, *_ in b.targets)
    show = tmp_path / "show.toml"
    show.write_text(show.read_text() + "\n[presets.wide]\njaw_open = 1\n")
    _step_until_loaded(app)
    assert app.presets.names() == ["smile", "wide"]
    assert not [t for t in threading.enumerate() if t.name.startswith("reload:")]


def test_screenshot_key_writes_a_png(app_factory, tmp_path):
    app = app_factory([], extra=f'\n[screenshot]\nfolder = "{tmp_path / "shots"}"\n')
    app.loop.step()
    app.surface.inject(key("s"))
    app.loop.step()
    shots = list((tmp_path / "shots").glob("puppeteer-*.png"))
    assert len(shots) == 1 and "screenshot saved" in app.messages.get("screenshot").text
    from PIL import Image
    assert Image.open(shots[0]).size == SIZE


def test_device_loss_is_on_screen(app_factory):
    app = app_factory([])
    app.loop.step()
    source = app.devices.devices[0].source
    source.device.unplug()
    assert source.wait_until(lambda: source.status == "lost", 5.0)
    app.loop.step()
    assert "sim faders lost" in app.messages.get(f"device:{app.devices.devices[0].spec.url}").text


def test_mouse_drag_orbits_and_wheel_zooms(app_factory):
    app = app_factory([])
    app.loop.step()
    cam = app.loop.camera
    az, dist = cam.azimuth, cam.distance
    inject = app.surface.inject
    inject(WindowInput("button", "left", "press", x=200.0, y=130.0))
    inject(WindowInput("cursor", x=260.0, y=130.0))
    inject(WindowInput("button", "left", "release", x=260.0, y=130.0))
    assert cam.azimuth == pytest.approx(az - 60 * 0.3)
    inject(WindowInput("scroll", x=0.0, y=2.0))
    assert cam.distance < dist
    inject(key("c"))
    assert app.loop.camera.azimuth == pytest.approx(az)


def test_help_and_transport_draw_and_keys_drive_the_transport(app_factory):
    from puppeteer.takes.transport import Transport
    app = app_factory([])
    app.loop.step()
    app.surface.inject(key("space"))
    assert "no take is playing" in app.messages.get("transport").text
    app.transport = Transport(10.0, playing=False, start=2.0)
    app.surface.inject(key("h"))
    app.surface.inject(key("p"))
    before = pixels(app)
    app.loop.step()
    app.surface.inject(key("space"))
    assert app.transport.playing
    app.surface.inject(key("space"))
    assert not app.transport.playing
    app.surface.inject(key("right"))
    assert app.transport.position(app.loop.time) == pytest.approx(7.0)
    app.loop.step()
    assert app.loop.errors == {}
    centre = np.abs(pixels(app) - before).max(axis=2)[SIZE[1] // 3: 2 * SIZE[1] // 3, SIZE[0] // 3: 2 * SIZE[0] // 3]
    assert (centre > 30).mean() > 0.2                # the help box sits in the middle


def test_without_presets_the_digits_recall_expressions(gl_ctx, tmp_path, sim):
    from puppeteer.app.live import LiveApp
    from puppeteer.app.show import Show
    from puppeteer.pipeline.surface import OffscreenSurface
    show = Show(path=None, size=SIZE, msaa=0, learn_mapping=tmp_path / "learned.toml")
    surface = OffscreenSurface(SIZE, ctx=gl_ctx)
    app = LiveApp(show, surface)
    try:
        first = app.state.space.expressions[0]
        assert app.keys.action_for("1") == f"preset:{first}"
        app.presets.ease = 0.0
        surface.inject(key("1"))
        app.loop.step()
        assert app.state.get(f"expression:{first}") == 1.0
        assert app.devices.rows() == []
        app.loop.step()
    finally:
        app.close()
        surface.close()


def test_reload_opens_added_devices_and_closes_removed_ones(app_factory, tmp_path):
    app = app_factory([])
    app.loop.step()
    first = app.devices.devices[0].source
    show = tmp_path / "show.toml"
    good = show.read_text()
    show.write_text(good + '\n[[device]]\nurl = "sim:xtouch_mini?pattern=random&seed=2&rate=5"\nlabel = "second"\n')
    app.loop.step()
    assert [d.spec.label for d in app.devices.devices] == ["sim faders", "second"]
    second = app.devices.devices[1].source
    assert second.wait_until(lambda: second.status == "connected", 5.0)
    assert app.devices.devices[0].source is first                       # unchanged: not reopened
    show.write_text(good.replace('label = "sim faders"', 'label = "renamed"'))
    app.loop.step()
    assert [d.spec.label for d in app.devices.devices] == ["renamed"]
    for thread in app.devices._closing:
        thread.join(5.0)
    assert second.status == "closed" and first.status == "connected"


def test_a_learn_file_with_only_comments_is_nothing_learned_yet(gl_ctx, tmp_path, sim):
    # all learned bindings removed leaves comments: the show must still start, and a real
    # mistake in the learn file must still stop it with one line
    from puppeteer.app.live import LiveApp
    from puppeteer.app.show import Show
    from puppeteer.pipeline.surface import OffscreenSurface
    from puppeteer.errors import UserError
    learned = tmp_path / "learned.toml"
    learned.write_text("# bindings learned with the panel's Learn button\n\n")
    show = Show(path=None, size=SIZE, msaa=0, learn_mapping=learned)
    surface = OffscreenSurface(SIZE, ctx=gl_ctx)
    try:
        app = LiveApp(show, surface)
        assert learned not in app.mapping_files(show)
        app.loop.step()
        app.close()
        learned.write_text("[[map]]\ncontrol = 3\n")
        with pytest.raises(UserError, match="learned.toml"):
            LiveApp(show, surface)
    finally:
        surface.close()
