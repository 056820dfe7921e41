"""Key bindings: defaults, presets on 1..9, show overrides, modifiers and the help rows."""

import pytest

from puppeteer.app.keys import APP_ACTIONS, DEFAULT_KEYS, KeyMap, check_binding, split_key
from puppeteer.errors import UserError


def test_defaults_cover_what_the_issue_asks_for():
    km = KeyMap()
    bound = {action.partition(":")[0] for action in km.bindings.values()}
    assert len(km.bindings) == len(DEFAULT_KEYS)
    for action in ("neutral", "blink", "record", "screenshot", "overlay", "panel", "fullscreen", "quit", "help"):
        assert action in bound


def test_presets_take_the_digits_and_overrides_win():
    km = KeyMap({"1": "blink", "x": "none", "ctrl+s": "screenshot"}, ["smile", "frown"])
    assert km.action_for("1") == "blink"
    assert km.action_for("2") == "preset:frown"
    assert km.action_for("3") is None
    assert km.action_for("x") is None
    assert km.action_for("s", frozenset({"ctrl"})) == "screenshot"
    assert km.action_for("n", frozenset({"shift"})) == "neutral"    # shift alone: same key
    assert km.action_for("b", frozenset({"shift"})) == "blink:toggle"  # unless shift+b is bound
    assert km.action_for("b", frozenset({"ctrl"})) is None


def test_help_rows_name_every_bound_action():
    km = KeyMap(presets=["smile"])
    rows = km.help_rows()
    text = " ".join(what for _, what in rows)
    assert "preset smile" in text and "quit" in text
    keys = " ".join(k for k, _ in rows)
    assert "escape" in keys and "f11" in keys


@pytest.mark.parametrize("key, action, words", [
    ("hyper+a", "neutral", "modifier"), ("ä", "neutral", "unknown key"),
    ("a", "explode", "unknown action"), ("a", "preset", "needs a name"),
    ("a", "seek:fast", "seek needs seconds"), ("a", "preset:nope", "unknown preset")])
def test_bad_bindings_are_one_line(key, action, words):
    with pytest.raises(UserError, match=words) as info:
        check_binding(key, action, {"smile": {}})
    assert "\n" not in str(info.value)


def test_split_key_and_all_actions_valid():
    assert split_key("Ctrl+Shift+S") == (frozenset({"ctrl", "shift"}), "s")
    for action in APP_ACTIONS:
        arg = {"preset": ":expression:happiness", "seek": ":+5", "speed": ":faster"}.get(action, "")
        check_binding("a", action + arg, {})
