"""The paper's coupling of closing and squeezing (3.3), per eye, and the wink."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eyelid_support import gap, margin_pairs
from puppeteer.face.eyelids.config import default_config
from puppeteer.face.eyelids.coupling import EyeLevels, alone, couple
from puppeteer.face.rig import default_rig

CFG = default_config()
level = st.floats(0.0, 1.0)


def coupled(rc, rq, lc, lq, blink=0.0):
    return couple(EyeLevels(rc, rq), EyeLevels(lc, lq), blink, CFG.wink_other, CFG.wink_fade)


@settings(max_examples=300, deadline=None)
@given(level, level, level, level, level)
def test_the_rule_per_eye(rc, rq, lc, lq, blink):
    right, left = coupled(rc, rq, lc, lq, blink)
    closes = (max(rc, blink), max(lc, blink))
    for e, (out, close, squeeze) in enumerate(((right, closes[0], rq), (left, closes[1], lq))):
        if squeeze > 0.5 * close:                                  # the squeeze shuts the lid
            assert out.close == min(1.0, 2.0 * squeeze) and out.squeeze == squeeze
        else:
            assert out.close == close
            other = (right, left)[1 - e].close
            if other <= CFG.wink_other:                            # closing alone: a wink
                assert out.squeeze == 0.5 * close
            elif other >= CFG.wink_fade:                           # closing together
                assert out.squeeze == squeeze
            else:
                assert squeeze <= out.squeeze <= 0.5 * close
        assert 0.0 <= out.close <= 1.0 and 0.0 <= out.squeeze <= 1.0
        assert out.close >= close                                  # coupling never opens an eye


def test_examples_from_the_paper():
    right, left = coupled(0.0, 0.3, 0.0, 0.0)          # squeezing alone closes the lid to twice the squeeze
    assert (right.close, right.squeeze) == (pytest.approx(0.6), 0.3)
    right, left = coupled(1.0, 0.0, 0.0, 0.0)          # a wink squeezes the winking eye by half
    assert (right.close, right.squeeze) == (1.0, 0.5) and (left.close, left.squeeze) == (0.0, 0.0)
    right, left = coupled(1.0, 0.0, 1.0, 0.0)          # both eyes closing: no squeeze
    assert right.squeeze == left.squeeze == 0.0
    right, left = coupled(0.0, 0.0, 0.0, 0.0, blink=1.0)  # a blink closes both, it is never a wink
    assert (right.close, right.squeeze, left.close, left.squeeze) == (1.0, 0.0, 1.0, 0.0)
    r, _ = coupled(0.9, 0.8, 0.0, 0.0)          # min, not the extraction's max: 2 x 0.8 caps at 1
    assert r.close == 1.0


def test_an_eye_shut_by_its_squeeze_counts_as_closing():
    right, left = coupled(1.0, 0.0, 0.0, 0.4)          # the left eye is shut to 0.8 by its squeeze
    assert left.close == pytest.approx(0.8) and right.squeeze == 0.0


def test_the_wink_squeeze_fades_continuously_as_the_other_eye_closes():
    others = np.linspace(0.0, 0.5, 201)
    squeezes = np.array([coupled(1.0, 0.0, o, 0.0)[0].squeeze for o in others])
    assert squeezes[0] == 0.5 and squeezes[-1] == 0.0
    assert np.all(np.diff(squeezes) <= 1e-12) and np.abs(np.diff(squeezes)).max() < 0.02
    assert alone(CFG.wink_other, CFG.wink_other, CFG.wink_fade) == 1.0
    assert alone(CFG.wink_fade, CFG.wink_other, CFG.wink_fade) == 0.0


def test_the_rig_solves_the_coupled_levels():
    rig = default_rig(0)
    stage = rig.stages[-1]
    block = slice(len(rig.controls) - len(stage.names), None)
    solved = rig.solved_levels({"orbicularis_oculi_palpebralis_left": 1.0})[-1]
    names = dict(zip(stage.names, solved))
    assert names["orbicularis_oculi_orbitalis_left"] == 0.5 and names["orbicularis_oculi_orbitalis_right"] == 0.0
    # a squeeze alone shuts the eye through the coupling: the margins meet at squeeze 0.5
    v = rig.solve({"orbicularis_oculi_orbitalis_right": 0.5})
    assert gap(v, margin_pairs(rig.mesh, "right")) < 1e-9
    assert gap(v, margin_pairs(rig.mesh, "left")) > 0.8
    # a wink looks like closing plus half the squeeze set by hand (with the other eye open)
    wink = rig.solve({"orbicularis_oculi_palpebralis_right": 1.0})
    by_hand = rig.solve({"orbicularis_oculi_palpebralis_right": 1.0, "orbicularis_oculi_orbitalis_right": 0.5})
    np.testing.assert_array_equal(wink, by_hand)
    assert rig.levels({"blink": 0.3})[block].tolist().count(0.3) == 1   # the set levels are kept as set
