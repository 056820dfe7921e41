"""Several sources on one target: how their values become one.

- ``latest``: the value of whichever source moved last (the default: two controllers on one
  muscle behave like one).
- ``max``: the largest current contribution (a fader and a pad on 'surprise': the pad can push
  above the fader, never below).
- ``sum``: the contributions added and clamped to the target's range (layering a base level and
  an accent).
"""

from __future__ import annotations

MODES = ("latest", "max", "sum")


def combine(mode: str, values: dict[int, float], latest: int, low: float, high: float) -> float:
    """Combine ``values`` (binding id -> value in target units); ``latest`` is the id that moved."""
    if mode == "max":
        out = max(values.values())
    elif mode == "sum":
        out = sum(values.values())
    elif mode == "latest":
        out = values[latest]
    else:
        raise ValueError(f"unknown combine mode {mode!r}; valid: {', '.join(MODES)}")
    return min(high, max(low, out))
