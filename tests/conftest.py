"""Shared fixtures: where the test recordings live."""

from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data"


@pytest.fixture
def hid_data() -> Path:
    return DATA / "hid"
