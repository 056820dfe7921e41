"""docs/expressions.md documents every emotion and every action unit of the configs."""

from pathlib import Path

import pytest

from puppeteer.face.controls import default_space

DOC = (Path(__file__).resolve().parent.parent / "docs" / "expressions.md").read_text()
SPACE = default_space()


@pytest.mark.parametrize("name", SPACE.expressions + SPACE.action_units)
def test_documented(name):
    assert f"| `{name}` |" in DOC
