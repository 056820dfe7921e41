"""docs/mappings.md documents every option, mode, curve, takeover, encoding, action and target."""

from pathlib import Path

import pytest

from puppeteer.mapping import combine, envelopes, relative, takeover
from puppeteer.mapping.curves import CURVES
from puppeteer.mapping.space import mapping_space
from puppeteer.mapping.spec import ACTIONS, MODES, ON_LOST, OPTIONS, SMOOTHING_KEYS, TOP_LEVEL

DOC = (Path(__file__).resolve().parent.parent / "docs" / "mappings.md").read_text()


@pytest.mark.parametrize("word", sorted(set(OPTIONS) | set(TOP_LEVEL) | set(SMOOTHING_KEYS)))
def test_every_key_is_documented(word):
    assert f"`{word}`" in DOC or f"{word} =" in DOC or f"`[{word}]`" in DOC or f"`[[{word}]]`" in DOC


@pytest.mark.parametrize("word", sorted(set(MODES) | set(CURVES) - {"table"} | set(takeover.MODES)
                                        | set(combine.MODES) | set(relative.ENCODINGS) | set(ON_LOST)
                                        | set(ACTIONS) | set(envelopes.MODES)))
def test_every_choice_is_documented(word):
    assert f"`{word}`" in DOC or f'"{word}"' in DOC or f"`{word}:" in DOC


def test_every_target_is_documented():
    space = mapping_space()
    for c in space.controls:
        stem = c.name.removesuffix("_left").removesuffix("_right")
        assert c.name in DOC or f"`{stem}_left/right`" in DOC, c.name
    for e in space.expressions:
        assert f"`{e}`" in DOC
