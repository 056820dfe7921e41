"""configs/face/mouth.toml: the default parses; a wrong value is one line naming it."""

from __future__ import annotations

import copy
import math
import tomllib

import pytest

from puppeteer import resources
from puppeteer.errors import UserError
from puppeteer.face import mouth_config


def default_doc() -> dict:
    return tomllib.loads(resources.config_path("face", "mouth.toml").read_text())


def test_default_config_parses_with_a_realistic_jaw():
    cfg = mouth_config.default_config()
    assert cfg.lips.grid == (24, 6)          # the paper's control grid
    assert math.radians(20) <= cfg.jaw.max_angle <= math.radians(32)
    assert cfg.jaw.corner_share == pytest.approx(1 / 3)


@pytest.mark.parametrize("section, key, value, words", [
    ("lips", "grid", [24], "expected a list of 2 numbers"),
    ("lips", "grid", [24.5, 6], "whole numbers"),
    ("lips", "reach", "far", "expected a number, got 'far' (a string)"),
    ("jaw", "max_angle_deg", 80, "80 is outside [0, 45]"),
    ("jaw", "corner_share", True, "expected a number, got True (a boolean)"),
    ("orbicularis_oris", "skin_fade", [1.0, 0.5], "skin_fade must rise"),
    ("lip_stretch", "most", 0.95, "0.95 is outside [0, 0.9]"),
    ("lip_stretch", "thin", "much", "expected a number, got 'much' (a string)"),
])
def test_bad_values_name_section_and_key(section, key, value, words):
    doc = copy.deepcopy(default_doc())
    doc[section][key] = value
    with pytest.raises(UserError) as info:
        mouth_config.parse(doc, "mouth.toml")
    message = str(info.value)
    assert words in message and f"{section}.{key}:" in message and "\n" not in message


def test_missing_section_and_broken_file(tmp_path):
    doc = default_doc()
    del doc["jaw"]
    with pytest.raises(UserError, match=r"missing table \[jaw\]"):
        mouth_config.parse(doc)
    bad = tmp_path / "mouth.toml"
    bad.write_text("[lips\n")
    with pytest.raises(UserError, match="mouth.toml"):
        mouth_config.load(bad)
