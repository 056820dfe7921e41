"""--set NAME=LEVEL parsing into a FaceState: good items, and one-line errors for bad ones."""

from __future__ import annotations

import pytest

from puppeteer.cli import options
from puppeteer.errors import UserError
from puppeteer.face.controls import default_space

SPACE = default_space()
MUSCLE = next(c.name for c in SPACE.controls if c.kind == "vector")
OTHER = next(c.name for c in SPACE.controls if c.kind == "vector" and c.name != MUSCLE)
SIGNED = next(c for c in SPACE.controls if c.low < 0)


def test_repeated_and_comma_lists():
    state = options.state_from_items([f"{MUSCLE}=0.5", f"{OTHER}=1, {SIGNED.name}={SIGNED.low}"], SPACE)
    assert state.get(MUSCLE) == 0.5 and state.get(OTHER) == 1.0 and state.get(SIGNED.name) == SIGNED.low
    assert set(state.as_dict()) == {MUSCLE, OTHER, SIGNED.name}


def test_later_items_win():
    assert options.state_from_items([f"{MUSCLE}=0.2,{MUSCLE}=0.7"], SPACE).get(MUSCLE) == 0.7


@pytest.mark.parametrize("item", ["smile", f"{MUSCLE}=", "=0.5", f"{MUSCLE}=high", f"{MUSCLE}=nan",
                                  f"{MUSCLE}=inf", f"{MUSCLE}:0.5"])
def test_malformed_items(item):
    with pytest.raises(UserError) as info:
        options.state_from_items([item], SPACE)
    message = str(info.value)
    assert f"malformed --set item {item!r}" in message and "NAME=LEVEL" in message and "\n" not in message


def test_empty_item_in_a_list():
    with pytest.raises(UserError, match="empty item"):
        options.state_from_items([f"{MUSCLE}=0.5,"], SPACE)


def test_unknown_name_lists_choices():
    with pytest.raises(UserError) as info:
        options.state_from_items([f"{MUSCLE}x=0.5"], SPACE)
    message = str(info.value)
    assert f"'{MUSCLE}x'" in message and f"did you mean {MUSCLE}" in message and "valid:" in message


@pytest.mark.parametrize("level", [1.5, -0.25])
def test_level_outside_the_controls_range(level):
    with pytest.raises(UserError) as info:
        options.state_from_items([f"{MUSCLE}={level}"], SPACE)
    assert f"level {level:g} for {MUSCLE} is outside its range [0, 1]" in str(info.value)


def test_signed_control_range_is_its_own():
    state = options.state_from_items([f"{SIGNED.name}=-0.5"], SPACE)
    assert state.get(SIGNED.name) == -0.5
    with pytest.raises(UserError, match=rf"outside its range \[{SIGNED.low:g}, {SIGNED.high:g}\]"):
        options.state_from_items([f"{SIGNED.name}={SIGNED.low - 0.5}"], SPACE)


def test_unknown_combine():
    with pytest.raises(UserError, match="unknown --combine 'paralel'; valid: parallel, sequential, sum"):
        options.check_combine_argument("paralel")
