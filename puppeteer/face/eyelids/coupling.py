"""The paper's coupling of closing and squeezing (3.3), as a pure function of the levels set.

The squeeze of the eye brings the lid down, and closing one eye alone (a wink) squeezes it. Per
eye, with c the closing (Orbicularis Oculi pars palpebralis) and q the squeeze (pars orbitalis):

    if q > 0.5 c:                  c = min(1, 2 q)
    else, if the eye closes alone: q = 0.5 c

(the extraction prints max(1.0, 2 q), which would close the eye fully at any squeeze; min is
what the paper's figures and its intent show, see docs/paper-map.md, correction 3). Applied to the levels before the
solve, so the solver sees the coupled levels and the schedule covers them.

What we decided the paper leaves open:
- The automatic or triggered ``blink`` closes both eyes: each eye's closing is first
  max(palpebralis, blink). A blink therefore never counts as a wink.
- "Closing alone" is judged on the other eye's closing after its own squeeze rule (an eye shut
  by its squeeze is being closed too). The eye closes alone when the other eye's closing is at
  most ``wink_other``; then the rule holds exactly. Between ``wink_other`` and ``wink_fade`` the
  added squeeze fades out linearly (q = max(q, 0.5 c a), a going from 1 to 0), so that a
  performer closing the second eye sees no jump in the first eye's cheek; from ``wink_fade`` up
  the eyes close together and the squeeze is left as set.
- Both eyes may count as closing alone when both closings are at most ``wink_other``; the added
  squeeze is then at most 0.5 wink_other, the rule as written.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class EyeLevels:
    """One eye's closing and squeeze levels, in [0, 1]."""

    close: float
    squeeze: float


def alone(other_close: float, wink_other: float, wink_fade: float) -> float:
    """1 when the other eye's closing is at most ``wink_other``, 0 from ``wink_fade``, linear between."""
    if other_close <= wink_other:
        return 1.0
    if other_close >= wink_fade:
        return 0.0
    return (wink_fade - other_close) / (wink_fade - wink_other)


def squeeze_rule(close: float, squeeze: float) -> tuple[float, bool]:
    """The first branch: (closing, True) raised to min(1, 2 q) when q > 0.5 c, else (c, False)."""
    if squeeze > 0.5 * close:
        return min(1.0, 2.0 * squeeze), True
    return close, False


def couple(right: EyeLevels, left: EyeLevels, blink: float = 0.0, wink_other: float = 0.1,
           wink_fade: float = 0.3) -> tuple[EyeLevels, EyeLevels]:
    """The coupled (right, left) levels for the levels set; see the module docstring."""
    closes = [max(right.close, blink), max(left.close, blink)]
    squeezes = [right.squeeze, left.squeeze]
    ruled = [squeeze_rule(c, q) for c, q in zip(closes, squeezes)]
    out = []
    for e in (0, 1):
        close, by_squeeze = ruled[e]
        squeeze = squeezes[e]
        if not by_squeeze:
            share = alone(ruled[1 - e][0], wink_other, wink_fade)
            squeeze = max(squeeze, 0.5 * close * share)
        out.append(EyeLevels(close, squeeze))
    return out[0], out[1]
