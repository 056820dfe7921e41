"""The suite's GL fixtures (tests/conftest.py): a fixture that builds its GL objects from
``gl_ctx`` gets that context current, whatever the test before it in this worker left current."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.render.context import headless_context


def test_a_context_made_and_released_in_this_process_leaves_none_current(gl_ctx):
    """What a drawing command run in-process does (its own context, released at its end): the
    fixture below is set up after it, before any function-scoped fixture runs."""
    other = headless_context()
    other.__enter__()
    other.release()


@pytest.fixture(scope="module")
def target(gl_ctx):
    fbo = gl_ctx.simple_framebuffer((4, 4))
    yield fbo
    fbo.release()


def test_a_module_fixture_set_up_after_it_draws_in_the_session_context(gl_ctx, target):
    target.use()
    target.clear(0.25, 0.5, 1.0, 1.0)
    pixels = np.frombuffer(target.read(components=3), np.uint8).reshape(-1, 3)
    assert np.abs(pixels.astype(int) - [64, 128, 255]).max() <= 1
