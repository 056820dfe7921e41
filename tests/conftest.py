"""Shared fixtures. The head is built once per session (and cached on disk between runs)."""

import pytest


@pytest.fixture(scope="session")
def head():
    from puppeteer.face.head import build_head
    return build_head(0)
