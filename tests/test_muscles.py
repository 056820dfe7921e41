"""Loading and validating muscle definitions (configs/face/muscles.toml format)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.face.mesh import REGION_NUMBER
from puppeteer.face.muscles import load_muscles, muscles_from_dict

GOOD = """
[muscle.zygomatic_major_right]
attachment = [-6.0, 1.0, 2.0]
insertion = [-2.5, -2.5, 5.0]
zone_angle = 35.0
rs = 2.5
rf = 6.0
k = 0.9
regions = ["right_lower_face", "right_middle_face"]
au = ["AU12"]
doc = "pulls the mouth corner up and back"

[muscle.procerus]
attachment = [0, 4, 3]
insertion = [0, 3, 6]
zone_angle = 40
rs = 1
rf = 3
k = 0.4
regions = ["right_upper_face", "left_upper_face"]
au = ["AU4"]
wrinkle_height = 0.05
wrinkle_count = 2
"""


def write(tmp_path, text):
    path = tmp_path / "muscles.toml"
    path.write_text(text)
    return path


def entry(**changes):
    base = {"attachment": [0.0, 0.0, 0.0], "insertion": [0.0, 0.0, 1.0], "zone_angle": 30.0,
            "rs": 1.0, "rf": 2.0, "k": 0.5, "regions": ["right_lower_face"], "au": ["AU12"]}
    base.update(changes)
    return {key: value for key, value in base.items() if value is not None}


def error_for(**changes) -> str:
    with pytest.raises(UserError) as info:
        muscles_from_dict({"muscle": {"m1": entry(**changes)}}, "muscles.toml")
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith("muscles.toml: muscle m1: ")
    return message


def test_loads_arrays_in_file_order(tmp_path):
    ms = load_muscles(write(tmp_path, GOOD))
    assert ms.names == ("zygomatic_major_right", "procerus")
    assert ms.v1.shape == ms.v2.shape == (2, 3)
    np.testing.assert_array_equal(ms.v1[0], [-6.0, 1.0, 2.0])
    np.testing.assert_allclose(ms.omega, [math.radians(35.0), math.radians(40.0)])
    np.testing.assert_array_equal(ms.rs, [2.5, 1.0])
    np.testing.assert_array_equal(ms.rf, [6.0, 3.0])
    np.testing.assert_array_equal(ms.k, [0.9, 0.4])
    assert ms.regions.shape == (2, 11) and ms.regions.dtype == bool
    assert np.flatnonzero(ms.regions[0]).tolist() == [REGION_NUMBER["right_lower_face"] - 1,
                                                       REGION_NUMBER["right_middle_face"] - 1]
    assert ms.region_names(1) == ["right_upper_face", "left_upper_face"]
    assert ms.au == (("AU12",), ("AU4",))
    assert ms.doc[0] == "pulls the mouth corner up and back" and ms.doc[1] == ""
    assert ms.wrinkle_count.tolist() == [0, 2] and ms.wrinkle_height[1] == 0.05
    assert ms.index("procerus") == 1
    with pytest.raises(ValueError):
        ms.v1[0, 0] = 1.0  # read-only: rigs cache data derived from these arrays


def test_as_dicts_round_trips(tmp_path):
    ms = load_muscles(write(tmp_path, GOOD))
    again = muscles_from_dict({"muscle": {d.pop("name"): d for d in ms.as_dicts()}})
    for field in ("v1", "v2", "omega", "rs", "rf", "k", "regions", "wrinkle_height", "wrinkle_count"):
        np.testing.assert_allclose(getattr(again, field), getattr(ms, field))
    assert again.au == ms.au and again.doc == ms.doc


@pytest.mark.parametrize("key", ["attachment", "insertion", "zone_angle", "rs", "rf", "k", "regions", "au"])
def test_missing_key_names_file_muscle_and_key(key):
    assert f"missing key '{key}'" in error_for(**{key: None})


def test_rs_not_less_than_rf():
    message = error_for(rs=3.0, rf=3.0)
    assert "rs 3 must be less than rf 3" in message


def test_unknown_region_suggests_closest_names():
    message = error_for(regions=["right_lower_fase"])
    assert "'right_lower_fase'" in message and "did you mean right_lower_face" in message
    assert "left_upper_face" in message  # the valid choices are listed


def test_unknown_key_suggests_closest():
    message = error_for(zone_angel=30.0)
    assert "unknown key 'zone_angel'" in message and "zone_angle" in message


@pytest.mark.parametrize("changes, words", [
    ({"attachment": [1.0, 2.0]}, "attachment must be a list of three numbers"),
    ({"insertion": [0.0, "a", 1.0]}, "insertion must be a finite number"),
    ({"insertion": [0.0, 0.0, 0.0]}, "same point"),
    ({"zone_angle": 0.0}, "zone_angle 0 must be in (0, 90]"),
    ({"zone_angle": 120.0}, "zone_angle 120 must be in (0, 90]"),
    ({"rs": -1.0}, "rs -1 must be greater than 0"),
    ({"k": -0.1}, "k -0.1 must be 0 or more"),
    ({"k": True}, "k must be a finite number"),
    ({"k": float("nan")}, "k must be a finite number"),
    ({"regions": []}, "regions is empty"),
    ({"regions": "right_lower_face"}, "regions must be a list of strings"),
    ({"au": ["smile"]}, "'smile' is not a FACS action unit"),
    ({"doc": 3}, "doc must be a string"),
    ({"wrinkle_count": 0}, "wrinkle_count must be a whole number from 1 to"),
    ({"wrinkle_count": 10**20}, "wrinkle_count must be a whole number from 1 to"),
    ({"wrinkle_height": -1.0, "wrinkle_count": 2}, "wrinkle_height -1 must be 0 or more"),
])
def test_bad_values(changes, words):
    assert words in error_for(**changes)


def test_not_a_table():
    with pytest.raises(UserError, match="muscle m1: must be a table"):
        muscles_from_dict({"muscle": {"m1": 3}}, "f.toml")


def test_file_level_errors(tmp_path):
    with pytest.raises(UserError, match="cannot read muscle file"):
        load_muscles(tmp_path / "absent.toml")
    with pytest.raises(UserError, match=r"muscles.toml:1:10: TOML syntax error"):
        load_muscles(write(tmp_path, "[muscle.a\n"))
    with pytest.raises(UserError, match="no \\[muscle.<name>\\] tables"):
        load_muscles(write(tmp_path, "title = 'x'\n"))


def test_placeholder_entry_reports_first_missing_key(tmp_path):
    # The shape of the skeleton's configs/face/muscles.toml before its geometry is filled in.
    path = write(tmp_path, "[muscle.frontalis_inner_right]\n")
    with pytest.raises(UserError) as info:
        load_muscles(path)
    assert str(info.value) == (f"{path}:1:1: muscle.frontalis_inner_right: missing key 'attachment' "
                               "(required: attachment, insertion, zone_angle, rs, rf, k, regions, au)")
