"""A take underneath live input (the show's [take]) and `puppeteer play` as the live app.

The live app runs offscreen on a fixed clock with a simulated nanoKONTROL2 whose faders go
through the real MIDI adapter and mapping; the take plays as the loop's first state source.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from puppeteer.pipeline.clock import FixedClock
from puppeteer.errors import UserError
from puppeteer.render.window import WindowInput
from tests.live_support import SIZE, make_app, settle, write_show
from tests.takes_support import write_take

FPS = 30.0
TAKE = {"zygomatic_major_left": 0.3, "zygomatic_major_right": 0.3, "jaw_open": 0.4}


@pytest.fixture
def overdub(gl_ctx, tmp_path, sim):
    """make(mode, script lines) -> a LiveApp playing a 2 s take of TAKE's levels under the faders."""
    write_take(tmp_path / "under.jsonl", {t: [v] * 61 for t, v in TAKE.items()}, FPS)
    apps = []

    def make(mode: str, script: list[str], extra: str = ""):
        table = f'\n[take]\npath = "under.jsonl"\nmode = "{mode}"\nrelease = 0.5\n{extra}'
        app = make_app(write_show(tmp_path, script, table), gl_ctx, clock=FixedClock(FPS))
        apps.append(app)
        assert app.devices.wait_connected(5.0) == []
        return app
    yield make
    for app in apps:
        app.close()
        app.surface.close()


def test_override_a_live_control_replaces_the_takes_value_for_that_control_only(overdub):
    app = overdub("override", ["0.0 fader1 1.0"])
    assert app.take_name == "under.jsonl" and app.loop.sources[0] is app.player
    settle(app, 1)
    live = app.state.get("zygomatic_major_left")
    assert live == pytest.approx(1.0) and app.state.get("zygomatic_major_right") == live   # fader1's targets
    assert app.state.get("jaw_open") == pytest.approx(TAKE["jaw_open"])                   # still the take's
    for _ in range(int(0.5 * FPS) + 3):                     # the fader rests longer than release
        app.loop.step()
    assert app.state.get("zygomatic_major_left") == pytest.approx(TAKE["zygomatic_major_left"])


def test_add_sums_live_and_take_and_clips_to_the_range(overdub):
    app = overdub("add", ["0.0 fader4 0.5", "0.0 fader1 0.9"])
    settle(app, 2)
    space = app.state.space
    expected_jaw = min(space.control("jaw_open").high, 0.5 + TAKE["jaw_open"])   # fader4 at half: 0.5
    assert app.state.get("jaw_open") == pytest.approx(expected_jaw, abs=0.01)
    zyg = space.control("zygomatic_major_left")
    assert 0.9 + TAKE["zygomatic_major_left"] > zyg.high
    assert app.state.get("zygomatic_major_left") == zyg.high                  # clipped
    for _ in range(5):                                                        # not added twice
        app.loop.step()
    assert app.state.get("jaw_open") == pytest.approx(expected_jaw, abs=0.01)


def test_the_transport_keys_drive_the_shows_take(overdub):
    app = overdub("take", [], extra="play = false\nloop = false")
    app.loop.step()
    assert not app.transport.playing
    inject = lambda name, mods=frozenset(): app.surface.inject(WindowInput("key", name, "press", mods))  # noqa: E731
    inject("right")
    assert app.transport.position(app.loop.time) == pytest.approx(min(5.0, app.transport.duration))
    inject("home")
    inject("right", frozenset({"shift"}))
    assert app.transport.position(app.loop.time) == pytest.approx(1.0)
    inject("equal")
    inject("comma")
    assert app.transport.speed == -2.0 and "speed -2x" in app.messages.get("transport").text
    inject("backspace")
    inject("l")
    inject("space")
    assert app.transport.speed == 1.0 and app.transport.loop and app.transport.playing
    before = app.transport.position(app.loop.time)
    for _ in range(6):
        app.loop.step()
    assert app.transport.position(app.loop.time) == pytest.approx(before + 6 / FPS)


def test_editing_the_take_table_swaps_the_take_and_a_bad_one_keeps_it(overdub, tmp_path):
    app = overdub("override", [])
    app.loop.step()
    player = app.player
    show = app.show.path
    write_take(tmp_path / "other.jsonl", {"jaw_open": [0.8] * 10}, FPS)
    show.write_text(show.read_text().replace('path = "under.jsonl"', 'path = "nope.jsonl"'))
    assert not app.reload_show()
    assert app.player is player and "nope.jsonl" in app.messages.get("show").text
    show.write_text(show.read_text().replace('path = "nope.jsonl"', 'path = "other.jsonl"'))
    assert app.reload_show()
    assert app.player is not player and app.take_name == "other.jsonl" and app.loop.sources.count(app.player) == 1
    app.loop.step()
    assert app.state.get("jaw_open") == pytest.approx(0.8)
    show.write_text(show.read_text().split("[take]")[0])
    assert app.reload_show()
    assert app.player is None and app.transport is None


@pytest.mark.parametrize("table, words", [
    ('[take]\nmode = "add"', "needs path"),
    ('[take]\npath = "none.jsonl"', "does not exist"),
    ('[take]\npath = "under.jsonl"\nmode = "mix"', "unknown take mode 'mix'.*valid: add, override, take"),
    ('[take]\npath = "under.jsonl"\nspeed = 20', "out of range"),
    ('[take]\npath = "under.jsonl"\nloop = "yes"', "true or false"),
    ('[take]\npath = "under.jsonl"\ntempo = 1', "unknown key .tempo. in \\[take\\]; valid: loop, mode, path")])
def test_bad_take_tables_are_one_line_with_the_line_number(tmp_path, table, words):
    from puppeteer.app.show import load_show
    write_take(tmp_path / "under.jsonl", {"jaw_open": [0.1, 0.2]}, FPS)
    path = write_show(tmp_path, None, "\n" + table)
    with pytest.raises(UserError, match=words) as info:
        load_show(path)
    message = str(info.value)
    assert "\n" not in message and re.match(rf"{re.escape(str(path))}:\d+(:\d+)?: ", message)


def test_play_is_the_live_app_on_a_fixed_clock(gl_ctx, tmp_path):
    """``play`` draws the take at the transport's position frame by frame, with the GUI, and
    two runs give the same pixels (overlay hidden: it shows frame times)."""
    from puppeteer.pipeline.surface import OffscreenSurface
    from puppeteer.takes.load import load_any
    from puppeteer.app.playback import PlayOptions, play
    ramp = np.linspace(0.0, 1.0, 31)
    take = load_any(write_take(tmp_path / "ramp.jsonl", {"jaw_open": list(ramp)}, FPS))
    shots = []
    for i, start in enumerate((0.25, 0.25, 0.75)):
        shots.append(tmp_path / f"shot{i}.png")
        surface = OffscreenSurface(SIZE, ctx=gl_ctx)
        try:
            drawn = play(take, surface, PlayOptions(SIZE, 0, start=start, overlay=False), FixedClock(FPS), 4, shots[-1])
        finally:
            surface.close()
        assert drawn == 4
    from PIL import Image
    a, b, c = (np.asarray(Image.open(p), dtype=np.int16) for p in shots)
    assert np.array_equal(a, b) and np.abs(a - c).max() > 30


def test_play_state_follows_the_transport(gl_ctx, tmp_path):
    from puppeteer.app.live import LiveApp
    from puppeteer.pipeline.surface import OffscreenSurface
    from puppeteer.takes.load import load_any
    from puppeteer.takes.overdub import take_player
    from puppeteer.app.playback import PlayOptions, play_show
    take = load_any(write_take(tmp_path / "ramp.jsonl", {"jaw_open": list(np.linspace(0, 1, 31))}, FPS))
    surface = OffscreenSurface(SIZE, ctx=gl_ctx)
    app = LiveApp(play_show(PlayOptions(SIZE, 0), "t"), surface, clock=FixedClock(FPS))
    try:
        player, transport = take_player(take, speed=0.5, start=0.2)
        app.play_take(player, transport, "ramp")
        for k in range(7):
            app.loop.step()
            expected = player.sample(0.2 + 0.5 * k / FPS)[take.targets.index("jaw_open")]
            assert app.state.get("jaw_open") == pytest.approx(expected) and 0.0 < expected < 1.0
        assert app.blink.count == 0 and not app.show.devices
    finally:
        app.close()
        surface.close()


def test_the_controllers_play_and_forward_buttons_drive_the_take(overdub):
    """The nanoKONTROL2's transport buttons (the shipped mapping's actions) through the real adapter."""
    from puppeteer import resources
    app = overdub("take", ["0.0 play 1.0", "0.05 play 0.0", "0.1 forward 1.0", "0.15 forward 0.0"],
                  extra="play = false\nloop = false")
    app.engine.load(resources.config_path("mappings", "nanokontrol2.toml"))
    assert not app.transport.playing
    settle(app, 4)
    assert app.transport.playing
    assert app.transport.duration < 5.0                                       # forward: +5 s, to the end
    assert app.transport.position(app.loop.time) == app.transport.duration
