"""The expression layer: emotions and action units to control levels, and how the sources combine."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from puppeteer.errors import UserError
from puppeteer.face import action_units, emotions
from puppeteer.face.controls import FaceState, default_space
from puppeteer.face.expressions import expression_layer, targets
from puppeteer.face.rig import default_rig

SPACE = default_space()
LAYER = expression_layer(SPACE)
EMOTIONS = LAYER.rules.names
REQUIRED_AUS = ["AU1", "AU2", "AU4", "AU5", "AU6", "AU7", "AU9", "AU10", "AU12", "AU14", "AU15", "AU16",
                "AU17", "AU18", "AU20", "AU22", "AU23", "AU24", "AU25", "AU26", "AU27", "AU43", "AU45", "AU46"]
MUSCLES = [c.name for c in SPACE.controls if c.kind == "vector"]

# Muscles an emotion must leave alone, by anatomy (sides folded): a smile never frowns, etc.
UNRELATED = {
    "happiness": ["corrugator_supercilii", "depressor_anguli_oris", "frontalis_inner", "frontalis_outer",
                  "levator_labii_superioris_alaeque_nasi", "risorius", "mentalis"],
    "sadness": ["zygomatic_major", "frontalis_outer", "risorius", "levator_labii_superioris_alaeque_nasi"],
    "surprise": ["corrugator_supercilii", "procerus", "depressor_anguli_oris", "zygomatic_major", "mentalis"],
    "fear": ["zygomatic_major", "levator_labii_superioris_alaeque_nasi", "mentalis"],
    "anger": ["frontalis_inner", "frontalis_major", "frontalis_outer", "zygomatic_major", "risorius"],
    "disgust": ["frontalis_outer", "frontalis_major", "zygomatic_major", "risorius"],
}


def sided(name):
    return SPACE.sides(name)


def resolve(**intensities):
    state = FaceState(SPACE)
    for name, value in intensities.items():
        state.set(f"expression:{name}", value)
    return LAYER.resolve(state)


def level(levels, control):
    return max(levels[SPACE.index[n]] for n in sided(control))


def test_the_six_emotions_and_the_required_action_units_exist():
    assert set(EMOTIONS) == {"happiness", "sadness", "surprise", "fear", "anger", "disgust"}
    assert set(REQUIRED_AUS) <= set(SPACE.action_units)
    assert SPACE.expressions == EMOTIONS


@pytest.mark.parametrize("emotion", sorted(UNRELATED))
def test_full_emotion_moves_its_prototype_muscles_and_no_unrelated_ones(emotion):
    levels = resolve(**{emotion: 1.0})
    proto = LAYER.rules.emfacs[EMOTIONS.index(emotion)]
    for au in proto:
        for control, gain in LAYER.aus.controls_of(au, SPACE).items():
            assert levels[SPACE.index[control]] >= 0.3 * gain, (emotion, au, control)
    for name in UNRELATED[emotion]:
        assert level(levels, name) == 0.0, (emotion, name)
    # and in general: no muscle moves that none of the emotion's recruited AUs or controls name
    e = EMOTIONS.index(emotion)
    reach = np.zeros(len(SPACE.controls), bool)
    n_aus = len(LAYER.aus.names)
    for t in LAYER.rules.target[LAYER.rules.emotion == e]:
        if t < n_aus:
            reach |= LAYER.aus.gains[t] > 0
        else:
            reach[t - n_aus] = True
    assert np.all(levels[~reach] == 0.0)


@pytest.mark.parametrize("emotion", sorted(UNRELATED))
def test_low_intensity_recruits_fewer_muscles(emotion):
    def active(i):
        return set(np.flatnonzero(resolve(**{emotion: i}) > 1e-6))
    mild, medium, full = active(0.15), active(0.5), active(1.0)
    assert mild and mild <= medium <= full and len(mild) < len(full)


def test_mild_versus_full_anger():
    mild, full = resolve(anger=0.3), resolve(anger=1.0)
    assert level(mild, "corrugator_supercilii") > 0.3                # the brows already lower
    for later in ("orbicularis_oris", "mentalis", "levator_labii_superioris"):
        assert level(mild, later) == 0.0 < level(full, later)        # pressed lips, snarl only later
    # the glare (AU5) is part of anger from early on: at 0.5 it reads as well as at 1 (issue 19)
    assert level(resolve(anger=0.5), "levator_palpebrae_superioris") > 0.5 * level(full, "levator_palpebrae_superioris")
    assert level(full, "corrugator_supercilii") > level(mild, "corrugator_supercilii")


def test_surprise_and_happiness_blend():
    both = resolve(surprise=1.0, happiness=0.8)
    s, h = resolve(surprise=1.0), resolve(happiness=0.8)
    for name in ("frontalis_inner", "frontalis_outer", "levator_palpebrae_superioris", "jaw_open"):
        assert level(both, name) == pytest.approx(level(s, name))    # the upper face and jaw of surprise
    assert level(both, "zygomatic_major") == pytest.approx(level(h, "zygomatic_major"))   # the smile
    assert not np.allclose(both, s) and not np.allclose(both, h)


def test_antagonists_give_way_in_a_blend():
    sad = resolve(sadness=1.0)
    bittersweet = resolve(sadness=1.0, happiness=1.0)
    assert level(bittersweet, "depressor_anguli_oris") < 0.5 * level(sad, "depressor_anguli_oris")
    assert level(bittersweet, "zygomatic_major") < level(resolve(happiness=1.0), "zygomatic_major")


intensity = st.floats(0.0, 1.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(intensity, min_size=6, max_size=6), st.integers(0, 5), st.floats(-1e-4, 1e-4))
def test_blends_are_continuous_in_the_intensities(values, which, nudge):
    base = dict(zip(EMOTIONS, values))
    moved = dict(base)
    moved[EMOTIONS[which]] = min(1.0, max(0.0, base[EMOTIONS[which]] + nudge))
    # bounded slope: smoothstep's steepest is 1.5 / (full - onset), suppression adds at most 1 per unit
    rules = LAYER.rules
    slope = float((1.5 * rules.level / (rules.full - rules.onset)).max() + rules.suppress.max() * 6)
    change = np.abs(resolve(**moved) - resolve(**base)).max()
    assert change <= slope * abs(moved[EMOTIONS[which]] - base[EMOTIONS[which]]) + 1e-12


@settings(max_examples=40, deadline=None)
@given(st.lists(intensity, min_size=6, max_size=6), st.lists(intensity, min_size=3, max_size=3))
def test_results_stay_within_the_controls_ranges(values, direct):
    state = FaceState(SPACE)
    for name, value in zip(EMOTIONS, values):
        state.set(f"expression:{name}", value)
    for au, value in zip(("AU1", "AU12", "AU27"), direct):
        state.set(f"au:{au}", value)
    levels = LAYER.resolve(state)
    low = np.array([c.low for c in SPACE.controls])
    high = np.array([c.high for c in SPACE.controls])
    assert np.all((levels >= low) & (levels <= high))


def test_sources_combine_by_maximum():
    state = FaceState(SPACE)
    assert np.array_equal(LAYER.resolve(state), state.levels)          # nothing set: the levels as they are
    state.set("zygomatic_major_right", 0.95)
    state.set("expression:happiness", 0.5)
    levels = LAYER.resolve(state)
    smile = resolve(happiness=0.5)
    assert levels[SPACE.index["zygomatic_major_right"]] == 0.95        # the slider wins where it is higher
    assert levels[SPACE.index["zygomatic_major_left"]] == pytest.approx(smile[SPACE.index["zygomatic_major_left"]])
    state.set("au:AU12", 1.0)                                           # a direct AU raises what emotions asked
    assert LAYER.resolve(state)[SPACE.index["zygomatic_major_left"]] == pytest.approx(1.0)


def test_action_units_sharing_a_muscle_combine_by_fuzzy_or():
    g1 = LAYER.aus.controls_of("AU1", SPACE)["frontalis_major_right"]
    g2 = LAYER.aus.controls_of("AU2", SPACE)["frontalis_major_right"]
    state = FaceState(SPACE)
    state.set("au:AU1", 0.6)
    state.set("au:AU2", 0.9)
    got = LAYER.resolve(state)[SPACE.index["frontalis_major_right"]]
    a, b = g1 * 0.6, g2 * 0.9
    assert got == pytest.approx(a + b - a * b)


@pytest.mark.parametrize("au,controls", [("AU26", ["jaw_open"]), ("AU27", ["jaw_open"]),
                                         ("AU5", ["levator_palpebrae_superioris"]),
                                         ("AU6", ["orbicularis_oculi_orbitalis"]),
                                         ("AU43", ["orbicularis_oculi_palpebralis"]), ("AU45", ["blink"]),
                                         ("AU18", ["orbicularis_oris"]), ("AU22", ["orbicularis_oris"]),
                                         ("AU23", ["orbicularis_oris"]), ("AU24", ["orbicularis_oris"]),
                                         ("AU12", ["zygomatic_major"]), ("AU4", ["corrugator_supercilii"])])
def test_action_units_map_to_their_controls(au, controls):
    got = LAYER.aus.controls_of(au, SPACE)
    for name in controls:
        assert all(n in got for n in sided(name)), (au, name, got)


def test_jaw_drop_is_part_of_mouth_stretch():
    drop = LAYER.aus.controls_of("AU26", SPACE)["jaw_open"]
    stretch = LAYER.aus.controls_of("AU27", SPACE)["jaw_open"]
    assert 0.0 < drop < stretch == 1.0


def test_wink_is_one_sided():
    got = LAYER.aus.controls_of("AU46", SPACE)
    assert "orbicularis_oculi_palpebralis_right" in got and "orbicularis_oculi_palpebralis_left" not in got


@pytest.mark.parametrize("name,expected", [("AU12", ("AU12", False)), ("au12", ("AU12", False)),
                                           ("AU01_r", ("AU1", True)), ("AU45_r", ("AU45", True)),
                                           ("12", ("AU12", False)), ("smile", ("smile", False))])
def test_au_names_as_facs_and_openface_write_them(name, expected):
    assert action_units.canonical(name) == expected


@pytest.mark.parametrize("value,expected", [(0.0, 0.0), (1.0, 0.2), (2.5, 0.5), (5.0, 1.0), (6.2, 1.0), (-0.3, 0.0)])
def test_openface_scale(value, expected):
    assert action_units.from_openface(value) == pytest.approx(expected)


def test_rig_solves_expressions_through_the_layer():
    rig = default_rig(0)
    state = FaceState(SPACE)
    state.set("expression:surprise", 0.7)
    state.set("au:AU12", 0.5)
    levels = LAYER.resolve(state)
    as_dict = {n: levels[SPACE.index[n]] for n in rig.controls}
    assert np.array_equal(rig.solve(state), rig.solve(as_dict))
    assert not np.array_equal(rig.solve(state), rig.solve(FaceState(SPACE)))


def test_bad_rules_are_one_line_user_errors():
    names = targets(SPACE, LAYER.aus.names)
    good = {"recruit": {"AU12": {"level": 1.0, "onset": 0.0, "full": 0.5}}}
    emotions.parse({"emotion": {"joy": good}}, names, "x.toml")
    bad = [
        ({"recruit": {"AU99": {"level": 1.0, "onset": 0.0, "full": 0.5}}}, "unknown target"),
        ({"recruit": {"AU12": {"level": 1.0, "onset": 0.6, "full": 0.5}}}, "onset 0.6 must be below full 0.5"),
        ({"recruit": {"AU12": {"level": 1.5, "onset": 0.0, "full": 0.5}}}, "level 1.5 must be a number in"),
        ({"recruit": {"AU12": {"level": 1.0}}}, "must be {level"),
        ({"recruit": {}}, "recruit must be a table"),
        ({**good, "suppress": {"AU12": 2}}, "must be a number in"),
        ({**good, "colour": "red"}, "unknown key 'colour'"),
    ]
    for entry, message in bad:
        with pytest.raises(UserError, match=message) as info:
            emotions.parse({"emotion": {"joy": entry}}, names, "x.toml")
        assert "\n" not in str(info.value) and "x.toml" in str(info.value)


def test_bad_action_units_are_one_line_user_errors():
    for table, message in [({"AU12": {"controls": {"zygomatic": 1.0}}}, "unknown control"),
                           ({"AU12": {"controls": {"zygomatic_major": 1.5}}}, r"must be a number in \(0, 1\]"),
                           ({"AU12": {"controls": {}}}, "controls must be a table"),
                           ({"smile": {"controls": {"zygomatic_major": 1.0}}}, "AU<number>")]:
        with pytest.raises(UserError, match=message) as info:
            action_units.parse({"au": table}, SPACE, "a.toml")
        assert "\n" not in str(info.value)
