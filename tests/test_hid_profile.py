"""HID profiles in devices/: loading, matching, errors; PadModel naming and shaping."""

from pathlib import Path

import pytest

from puppeteer.errors import UserError
from puppeteer.inputs.hid.pad import PadModel
from puppeteer.inputs.hid.profile import load_profile, load_profiles, profile_for
from puppeteer.inputs.hid.replay import parse_recording

DATA = Path(__file__).parent / "data" / "hid"


def recording(name):
    return parse_recording((DATA / f"{name}.txt").read_text())[0]


def test_shipped_profiles_cover_the_dualshock4_and_a_directinput_pad():
    profiles = load_profiles()
    ds4 = profile_for(0x054C, 0x09CC, profiles)
    assert ds4.name == "dualshock4" and ds4.friendly("button_2") == "cross"
    dinput = profile_for(0x046D, 0xC216, profiles)
    assert dinput.name == "directinput-pad" and dinput.friendly("rz") == "right_stick_y"
    assert profile_for(0x06A3, 0xFF0D, profiles).friendly("rudder") == "right_stick_x"
    unknown = profile_for(0x1234, 0x5678, profiles, fallback_name="Mystery pad")
    assert unknown.name == "Mystery pad" and unknown.friendly("x") == "x"


@pytest.mark.parametrize("name", ["dualshock4", "dualsense", "saitek"])
def test_every_name_of_a_profile_exists_on_its_real_descriptor(name):
    rec = recording(name)
    profile = profile_for(rec.vendor_id, rec.product_id)
    model = PadModel(profile.name, rec.descriptor, profile)
    assert profile.path is not None
    assert set(profile.names.values()) <= set(model.names())
    assert {"dpad_up", "left_stick_x", "right_stick_y"} <= set(model.names())
    assert all(s.x in model.controls and s.y in model.controls for s in profile.sticks)


def test_profile_errors_name_the_file_and_the_problem(tmp_path):
    bad = tmp_path / "pad.toml"
    bad.write_text('name = "x"\nkind = "hid"\nids = ["zz:01"]\n[controls]\n')
    with pytest.raises(UserError, match=r"pad\.toml:3:1: ids: bad device id 'zz:01'"):
        load_profile(bad)
    bad.write_text('name = "x"\nkind = "hid"\nids = ["0001:0002"]\n[controls]\n'
                   '[calibration.x]\nminimum = 10\nmaximum = 5\n')
    with pytest.raises(UserError, match="calibration.x"):
        load_profile(bad)
    bad.write_text('[device\n')
    with pytest.raises(UserError, match="pad.toml"):
        load_profile(bad)
    other = tmp_path / "midi.toml"
    other.write_text('name = "nanokontrol2"\nkind = "midi"\n[controls]\n')
    assert load_profile(other) is None


def dualshock4_model():
    rec = recording("dualshock4")
    return PadModel("dualshock4", rec.descriptor, profile_for(rec.vendor_id, rec.product_id)), rec


def report(x=0x80, y=0x80, l2=0, hat=8, buttons=0):
    r = bytearray(64)
    r[0], r[1], r[2], r[3], r[4] = 1, x, y, 0x80, 0x80
    v = hat | (buttons << 4)
    r[5], r[6] = v & 0xFF, (v >> 8) & 0xFF
    r[8] = l2
    return bytes(r)


def test_up_is_one_after_inversion_and_triggers_are_zero_to_one():
    model, _ = dualshock4_model()
    model.feed(report())
    up = {model.name_of(e.control): e.value for e in model.feed(report(y=0x00))}
    assert up["left_stick_y"] == pytest.approx(1.0) and model.values["left_stick_x"] == 0.5
    half = {model.name_of(e.control): e.value for e in model.feed(report(l2=0x80))}
    assert half["left_trigger"] == pytest.approx(128 / 255)


def test_only_changes_are_sent_and_bad_reports_hold_the_last_values():
    model, _ = dualshock4_model()
    first = model.feed(report(x=0xFF))
    assert {model.name_of(e.control) for e in first} >= {"left_stick_x", "cross", "dpad_up"}
    assert model.feed(report(x=0xFF)) == []
    before = dict(model.values)
    assert model.feed(b"\x01\x02") == [] and model.feed(b"\x99" * 64) == []
    assert model.values == before and sum(model.bad.values()) == 2


def test_small_stick_noise_is_inside_the_dead_zone_and_set_centre_recentres():
    model, _ = dualshock4_model()
    model.feed(report(x=0x83, y=0x7D))
    assert model.values["left_stick_x"] == 0.5 and model.values["left_stick_y"] == 0.5
    # a worn stick resting far off centre: take its rest as the centre
    model.feed(report(x=0xA0))
    assert model.values["left_stick_x"] > 0.55
    model.set_centre()
    events = model.feed(report(x=0xA1))
    assert {model.name_of(e.control): e.value for e in events}.get("left_stick_x", model.values["left_stick_x"]) == 0.5


def test_buttons_carry_velocity_and_hat_becomes_four_buttons():
    model, _ = dualshock4_model()
    events = {model.name_of(e.control): e for e in model.feed(report(hat=2, buttons=0b10))}
    assert events["cross"].value == 1.0 and events["cross"].velocity == 1.0
    assert events["cross"].kind == "button"
    assert events["dpad_right"].value == 1.0 and events["dpad_up"].value == 0.0
