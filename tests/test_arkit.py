"""ARKit's 52 blendshapes from the face state (configs/arkit.toml, puppeteer/face/arkit.py)."""

import numpy as np
import pytest

from puppeteer import configfile
from puppeteer.face.arkit import ARKIT_SHAPES, arkit_table, arkit_weights, parse

SHAPE = {name: i for i, name in enumerate(ARKIT_SHAPES)}


def only(weights, expected: dict[str, float], tol: float = 1e-9) -> None:
    """The named shapes at their levels, every other shape at 0."""
    for name, value in expected.items():
        assert weights[SHAPE[name]] == pytest.approx(value, abs=tol), name
    others = [n for n in ARKIT_SHAPES if n not in expected and abs(weights[SHAPE[n]]) > tol]
    assert others == []


def test_the_table_names_the_52_shapes_with_a_doc_and_facs_line(space):
    table = arkit_table(space)
    assert table.names == ARKIT_SHAPES and len(set(ARKIT_SHAPES)) == 52
    assert all(d.strip() for d in table.docs) and all(f.strip() for f in table.facs)
    assert all("AU" in f for f in table.facs)


def test_neutral_face_is_all_zero(state):
    w = arkit_weights(state)
    assert w.shape == (52,) and not w.any()


@pytest.mark.parametrize("level", [0.35, 0.8])
def test_smile_gives_mouth_smile_left_and_right(state, level):
    state.set("zygomatic_major_left", level)
    state.set("zygomatic_major_right", level)
    only(arkit_weights(state), {"mouthSmileLeft": level, "mouthSmileRight": level})


def test_one_sided_smile_is_the_subjects_side(state):
    state.set("zygomatic_major_left", 0.6)
    only(arkit_weights(state), {"mouthSmileLeft": 0.6})


def test_blink_gives_eye_blink_left_and_right(state):
    state.set("blink", 0.9)
    only(arkit_weights(state), {"eyeBlinkLeft": 0.9, "eyeBlinkRight": 0.9})


def test_gaze_right_is_look_out_right_and_look_in_left(state):
    state.set("gaze_x", -0.7)            # -1: to the subject's right
    only(arkit_weights(state), {"eyeLookOutRight": 0.7, "eyeLookInLeft": 0.7})
    state.set("gaze_x", 0.4)
    only(arkit_weights(state), {"eyeLookOutLeft": 0.4, "eyeLookInRight": 0.4})


def test_gaze_up_and_down(state):
    state.set("gaze_y", -0.5)
    only(arkit_weights(state), {"eyeLookDownLeft": 0.5, "eyeLookDownRight": 0.5})


def test_jaw_gives_jaw_open(state):
    state.set("jaw_open", 0.55)
    only(arkit_weights(state), {"jawOpen": 0.55})


def test_action_units_are_resolved_first(state):
    state.set("au:AU12", 0.5)            # lip corner puller = zygomatic major at gain 1
    only(arkit_weights(state), {"mouthSmileLeft": 0.5, "mouthSmileRight": 0.5})


def test_weights_are_clipped_to_one(state):
    state.set("orbicularis_oculi_palpebralis_left", 0.8)
    state.set("blink", 0.8)
    assert arkit_weights(state)[SHAPE["eyeBlinkLeft"]] == 1.0


def test_import_inverts_export_for_random_faces(space):
    table = arkit_table(space)
    rng = np.random.default_rng(7)
    levels = np.array([[rng.uniform(c.low, c.high) for c in space.controls] for _ in range(300)])
    weights = table.weights_of_levels(levels)
    back = table.levels_of_weights(weights)
    assert np.abs(table.weights_of_levels(back) - weights).max() < 1e-9
    for name in ("jaw_open", "risorius_left", "gaze_x", "orbicularis_oris"):   # alone in their shapes
        j = space.index[name]
        assert np.abs(back[:, j] - levels[:, j]).max() < 1e-9, name


def test_import_of_a_blend_writes_the_imported_control(space):
    table = arkit_table(space)
    w = np.zeros(52)
    w[SHAPE["eyeBlinkLeft"]] = 0.6
    levels = table.levels_of_weights(w)
    assert levels[space.index["orbicularis_oculi_palpebralis_left"]] == pytest.approx(0.6)
    assert levels[space.index["blink"]] == 0.0          # in [import] leave


def test_a_rig_without_a_control_shows_no_shape_for_it(space):
    class Rig:                      # a rigged face with no jaw stage
        controls = tuple(n for n in space.names if n != "jaw_open")
    table = arkit_table(space, Rig())
    levels = np.zeros(len(space.controls))
    levels[space.index["jaw_open"]] = 0.9
    levels[space.index["gaze_x"]] = 0.5
    w = table.weights_of_levels(levels)
    assert w[SHAPE["jawOpen"]] == 0.0 and w[SHAPE["eyeLookOutLeft"]] == 0.5


def _doc(text: str) -> configfile.Document:
    return configfile.parse(text, "arkit.toml", "ARKit table")


def _full(replace: dict[str, str]) -> str:
    out = []
    for name in ARKIT_SHAPES:
        body = replace.get(name, 'facs = "AU0"\ndoc = "d"\nfrom = {}')
        out.append(f"[shape.{name}]\n{body}\n")
    return "\n".join(out)


def test_bad_files_say_what_is_wrong(space):
    with pytest.raises(configfile.ConfigError, match="missing ARKit shapes: tongueOut"):
        parse(_doc(_full({}).split("[shape.tongueOut]")[0]), space)
    with pytest.raises(configfile.ConfigError, match="unknown ARKit shape 'tongueOutt'; did you mean tongueOut"):
        parse(_doc(_full({}).replace("[shape.tongueOut]", "[shape.tongueOutt]")), space)
    with pytest.raises(configfile.ConfigError, match="unknown face control 'zygomatic'"):
        parse(_doc(_full({"jawOpen": 'facs = "AU26"\ndoc = "d"\nfrom = { zygomatic = 1.0 }'})), space)
    with pytest.raises(configfile.ConfigError, match=r"in \(0, 1\] \(its range starts at 0\)"):
        parse(_doc(_full({"jawOpen": 'facs = "AU26"\ndoc = "d"\nfrom = { jaw_open = -1.0 }'})), space)
    with pytest.raises(configfile.ConfigError, match="gain"):
        parse(_doc(_full({"jawOpen": 'facs = "AU26"\ndoc = "d"\nfrom = { jaw_open = 2.0 }'})), space)


def test_an_action_unit_leaves_a_gaze_below_zero_alone(state):
    state.set("gaze_x", -0.6)
    state.set("au:AU26", 1.0)            # jaw drop: jaw_open 0.45
    only(arkit_weights(state), {"eyeLookOutRight": 0.6, "eyeLookInLeft": 0.6, "jawOpen": 0.45})
