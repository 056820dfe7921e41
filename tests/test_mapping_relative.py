"""Relative encoder encodings and accumulation."""

import pytest

from puppeteer.mapping.relative import Accumulator, decode


@pytest.mark.parametrize("encoding, up, down", [
    ("twos_complement", {1: 1, 5: 5, 63: 63}, {127: -1, 123: -5, 65: -63}),
    ("binary_offset", {65: 1, 69: 5, 127: 63}, {63: -1, 59: -5, 0: -64}),
    ("sign_bit", {1: 1, 5: 5, 63: 63}, {65: -1, 69: -5, 127: -63}),
])
def test_encodings(encoding, up, down):
    for raw, step in {**up, **down}.items():
        assert decode(raw, encoding) == step


def test_unknown_encoding():
    with pytest.raises(ValueError, match="twos_complement"):
        decode(1, "gray")


def test_accumulates_from_the_current_value_and_clamps():
    step = 0.05
    acc = Accumulator(step)
    assert acc.add(2, 0.5) == pytest.approx(0.5 + 2 * step)
    assert acc.add(-1, 0.0) == pytest.approx(0.5 + step)      # its own value, not the reference
    assert acc.add(1000, 0.0) == 1.0
    acc.reset()
    assert acc.add(-1, 0.3) == pytest.approx(0.3 - step)
