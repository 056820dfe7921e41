"""Mapping files: what loads, and the one-line errors (file, line, closest names) for what does not."""

from pathlib import Path

import pytest

from puppeteer import resources
from puppeteer.errors import UserError
from puppeteer.inputs import profiles
from puppeteer.mapping.loader import load_mapping, parse_mapping

GOOD = """\
# a comment
device = "nanokontrol2"

[defaults]
takeover = "pickup"

[[map]]
control = "fader1"
targets = ["zygomatic_major_left", "zygomatic_major_right"]

[[map]]
control = "knob1"
channel = 3
target = "jaw_open"
takeover = "jump"
curve = [[0, 0], [0.5, 0.2], [1, 1]]

[[map]]
control = "play"
action = "preset:smile"
"""


def error_of(text, tmp_path, space=None) -> str:
    path = tmp_path / "m.toml"
    path.write_text(text)
    with pytest.raises(UserError) as exc:
        load_mapping(path, space)
    message = str(exc.value)
    assert "\n" not in message and message.startswith(f"{path}:")
    return message


def line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def test_a_good_file_resolves_names_defaults_and_channels():
    m = parse_mapping(GOOD, "g.toml")
    fader, knob, play = m.bindings
    nano = profiles.get("nanokontrol2")
    assert fader.address == nano.address_of("fader1") and fader.mode == "absolute"
    assert fader["takeover"] == "pickup" and knob["takeover"] == "jump"
    assert knob.address == nano.address_of("knob1").replace("cc:1:", "cc:3:")
    assert knob["curve"][1] == [0.0, 0.2, 1.0]
    assert (play.action, play.action_arg, play.mode) == ("preset", "smile", "momentary")
    assert fader.line == line_of(GOOD, "[[map]]")


def test_syntax_error_names_the_line(tmp_path):
    text = GOOD.replace('target = "jaw_open"', 'target = jaw_open"')
    message = error_of(text, tmp_path)
    column = text.splitlines()[line_of(text, 'jaw_open') - 1].index("jaw_open") + 1
    assert f":{line_of(text, 'jaw_open')}:{column}: TOML syntax error" in message


def test_unknown_target_gives_line_and_closest_names(tmp_path):
    text = GOOD.replace('target = "jaw_open"', 'target = "jaw_opn"')
    message = error_of(text, tmp_path)
    assert f":{line_of(text, 'jaw_opn')}:" in message and "did you mean jaw_open" in message


def test_unknown_target_in_a_list(tmp_path):
    text = GOOD.replace('"zygomatic_major_right"', '"zygomatic_majr_right"')
    message = error_of(text, tmp_path)
    assert f":{line_of(text, 'zygomatic_majr_right')}:" in message and "zygomatic_major_right" in message


def test_unknown_expression(tmp_path):
    text = GOOD.replace('target = "jaw_open"', 'target = "expression:happyness"')
    assert "did you mean happiness" in error_of(text, tmp_path)


def test_bad_curve_names_the_choices(tmp_path):
    text = GOOD.replace("curve = [[0, 0], [0.5, 0.2], [1, 1]]", 'curve = "cubic"')
    message = error_of(text, tmp_path)
    assert f":{line_of(text, 'cubic')}:1: map[2].curve: unknown value 'cubic'" in message and "s-curve" in message


def test_bad_curve_table(tmp_path):
    text = GOOD.replace("[0.5, 0.2]", "[0.5, 2.0]")
    assert "outside 0..1" in error_of(text, tmp_path)


def test_unknown_option_and_control_get_hints(tmp_path):
    text = GOOD.replace('takeover = "jump"', 'takeovr = "jump"')
    assert "did you mean takeover" in error_of(text, tmp_path)
    text = GOOD.replace('control = "knob1"', 'control = "knb1"')
    message = error_of(text, tmp_path)
    assert f":{line_of(text, 'knb1')}:" in message and "knob1" in message


def test_structural_errors(tmp_path):
    assert "exactly one of target, targets or action" in error_of(
        GOOD.replace('action = "preset:smile"', ""), tmp_path)
    assert "has no control" in error_of(GOOD.replace('control = "play"\n', ""), tmp_path)
    assert "preset needs a name" in error_of(GOOD.replace("preset:smile", "preset"), tmp_path)
    assert "did you mean record" in error_of(GOOD.replace("preset:smile", "recrd"), tmp_path)
    assert "channel 1..16" in error_of(GOOD.replace("channel = 3", "channel = 17"), tmp_path)
    assert "did you mean defaults" in error_of("defualts = 1\n", tmp_path)


def test_conflicting_combine_modes(tmp_path):
    text = GOOD + '\n[[map]]\ncontrol = "fader2"\ntarget = "zygomatic_major_left"\ncombine = "max"\n'
    message = error_of(text, tmp_path)
    assert "combines by 'max'" in message and f"line {line_of(GOOD, '[[map]]')}" in message


def test_missing_file_is_one_line(tmp_path):
    with pytest.raises(UserError, match="cannot read mapping file"):
        load_mapping(tmp_path / "nope.toml")


@pytest.mark.parametrize("profile", sorted(profiles.profiles()))
def test_every_profile_has_a_default_mapping_that_loads(profile):
    p = profiles.get(profile)
    path = resources.config_path("mappings", p.mapping)
    m = load_mapping(path)
    targets = {t for b in m.bindings for t in b.targets}
    assert {"zygomatic_major_left", "zygomatic_major_right", "jaw_open"} <= targets
    assert any(t.startswith("expression:") for t in targets) and "blink" in targets
    assert all(b.device == p.name for b in m.bindings)
    assert all(b.control in p.controls for b in m.bindings)


def test_every_mapping_file_in_configs_loads():
    files = sorted(Path(resources.config_path("mappings")).glob("*.toml"))
    assert files
    for f in files:
        assert load_mapping(f).bindings
