"""``puppeteer live`` options over the show file: size, MSAA, vsync, overlay, panel, pacing."""

import argparse

import pytest

from puppeteer.cli import cmd_live
from puppeteer.errors import UserError
from tests.live_support import write_show


def args(**kw) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    cmd_live.add_arguments(parser)
    ns = parser.parse_args([])
    for k, v in kw.items():
        setattr(ns, k, v)
    return ns


def test_options_override_the_show(tmp_path):
    config = str(write_show(tmp_path))
    show, notes = cmd_live._show(args(config=config, size="800x600", msaa=2, no_vsync=True,
                                      no_overlay=True, panel=True, fullscreen=True, monitor=1))
    assert (show.size, show.msaa, show.vsync, show.overlay, show.panel) == ((800, 600), 2, False, False, True)
    assert show.fullscreen and show.monitor == 1 and notes == []


def test_aa_and_scale_options_override_the_show(tmp_path):
    config = str(write_show(tmp_path))
    show, _ = cmd_live._show(args(config=config, aa="msaa4", scale="auto"))
    assert (show.antialias.samples, show.antialias.fxaa, show.scale) == (4, False, "auto")
    show, _ = cmd_live._show(args(config=config, msaa=2, scale="0.5"))
    assert (show.antialias.name, show.scale) == ("msaa2", 0.5)


def test_endless_offscreen_runs_are_paced_and_counted_ones_are_not(tmp_path):
    config = str(write_show(tmp_path))
    assert cmd_live._show(args(config=config, offscreen=True))[0].fps == 60.0
    assert cmd_live._show(args(config=config, offscreen=True, frames=10))[0].fps is None
    assert cmd_live._show(args(config=config, offscreen=True, fps=25.0))[0].fps == 25.0


@pytest.mark.parametrize("kw, words", [({"monitor": -1}, "--monitor"), ({"fps": 0.5}, "--fps"),
                                       ({"msaa": 5}, "sample count"), ({"size": "0x10"}, "image size"),
                                       ({"aa": "smaa"}, "msaa4"), ({"aa": "fxaa", "msaa": 4}, "not both"),
                                       ({"scale": "0.1"}, "0.25..1")])
def test_bad_options_are_user_errors(tmp_path, kw, words):
    with pytest.raises(UserError, match=words):
        cmd_live._show(args(config=str(write_show(tmp_path)), **kw))


def test_without_a_show_the_missing_subsystems_are_noted(monkeypatch):
    from puppeteer.inputs import discover
    monkeypatch.setattr(discover, "LISTERS", {"midi": lambda: (_ for _ in ()).throw(discover.Unavailable("no ALSA sequencer")),
                                              "serial": lambda: []})
    show, notes = cmd_live._show(args())
    assert notes[0] == "midi: no ALSA sequencer" and notes[1] == "serial: no devices found"
    assert "configs/shows/demo.toml" in notes[-1] and show.panel and show.devices == ()


def test_detected_devices_get_their_profiles_default_mapping():
    from puppeteer import resources
    from puppeteer.app.detect import detect, detected_show
    from puppeteer.inputs.discover import Found
    found = detect({"midi": lambda: [Found("midi", "nanoKONTROL2 MIDI 1", "in/out", "nanokontrol2",
                                           "midi:nanoKONTROL2 MIDI 1"),
                                     Found("midi", "Mystery Synth", "in", None, "midi:Mystery Synth")],
                    "hid": lambda: 1 / 0})
    assert [d.url for d in found.devices] == ["midi:nanoKONTROL2 MIDI 1"]
    assert found.devices[0].mapping == resources.config_path("mappings", "nanokontrol2.toml")
    assert "Mystery Synth" in found.ignored[0] and found.missing[0].startswith("hid: cannot list devices")
    show = detected_show(found)
    assert not show.panel and show.mapping_files() == (found.devices[0].mapping,)
