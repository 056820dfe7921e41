"""Device profiles in devices/: factory layouts, port patterns, and their validation."""

import pytest

from puppeteer.errors import UserError
from puppeteer.inputs import profiles
from puppeteer.inputs.midi import address
from puppeteer.inputs.profiles import parse_profile
from puppeteer.inputs.select import selects


def kinds(profile, type_):
    return sorted(c.name for c in profile.controls.values() if c.type == type_)


def test_nanokontrol2_factory_layout():
    p = profiles.get("nanokontrol2")
    faders = [address.parse(p.address_of(f"fader{i}")) for i in range(1, 9)]
    knobs = [address.parse(p.address_of(f"knob{i}")) for i in range(1, 9)]
    assert [a.number for a in faders] == list(range(0, 8))
    assert [a.number for a in knobs] == list(range(16, 24))
    assert {a.channel for a in faders + knobs} == {1}
    assert len(kinds(p, "button")) == 24 + 11


def test_midimix_factory_layout():
    p = profiles.get("midimix")
    assert len(kinds(p, "fader")) == 9 and len(kinds(p, "knob")) == 24
    strip1 = [address.parse(p.address_of(n)).number for n in ("knob1a", "knob1b", "knob1c", "fader1")]
    assert strip1 == [strip1[0] + i for i in range(4)]                 # a strip is four CCs in a row
    assert address.parse(p.address_of("mute1")).kind == "note"


def test_xtouch_mini_layers():
    p = profiles.get("xtouch_mini")
    a = [address.parse(p.address_of(f"encoder{i}a")) for i in range(1, 9)]
    b = [address.parse(p.address_of(f"encoder{i}b")) for i in range(1, 9)]
    assert {x.channel for x in a + b} == {11}
    assert not {x.number for x in a} & {x.number for x in b}
    assert all(p.controls[f"encoder{i}a"].feedback for i in range(1, 9))


@pytest.mark.parametrize("name, port", [
    ("nanokontrol2", "nanoKONTROL2:nanoKONTROL2 MIDI 1 20:0"), ("nanokontrol2", "nanoKONTROL2 SLIDER/KNOB"),
    ("midimix", "MIDI Mix:MIDI Mix MIDI 1 24:0"), ("midimix", "MIDI Mix"),
    ("xtouch_mini", "X-TOUCH MINI:X-TOUCH MINI MIDI 1 28:0"),
])
def test_port_names_find_their_profile(name, port):
    assert profiles.match_port(port).name == name
    assert selects(name, port)
    others = [n for n in profiles.profiles() if n != name]
    assert not any(selects(n, port) for n in others)


def test_selector_forms():
    port = "nanoKONTROL2:nanoKONTROL2 MIDI 1 20:0"
    assert selects("", port) and selects("*", port) and selects(None, port)
    assert selects("nanoKONTROL2", port) and selects("nano*20:0", port)
    assert not selects("Launchpad", port)


def test_every_address_in_every_profile_is_valid():
    for p in profiles.profiles().values():
        if p.kind != "midi":
            continue  # HID and serial addresses are checked by their own tests
        for c in p.controls.values():
            assert str(address.parse(c.address)) == c.address


def test_bad_profiles_say_what_is_wrong(tmp_path):
    with pytest.raises(UserError, match="needs 'name'"):
        parse_profile(tmp_path / "x.toml", {"controls": {}})
    with pytest.raises(UserError, match="bad number '200'"):
        parse_profile(tmp_path / "x.toml", {"name": "x", "controls": {"a": "cc:1:200"}})
    with pytest.raises(UserError, match="did you mean fader"):
        parse_profile(tmp_path / "x.toml", {"name": "x", "controls": {"a": {"address": "cc:1:2", "type": "fadr"}}})


def test_profiles_of_other_kinds_are_kept_loosely(tmp_path):
    p = parse_profile(tmp_path / "pad.toml", {"name": "pad", "kind": "hid", "ids": ["054c:09cc"],
                                              "controls": {"cross": {"type": "button"}}})
    assert p.kind == "hid" and p.data["ids"] == ["054c:09cc"]
    assert p.address_of("cross") == "cross"
    with pytest.raises(UserError, match="did you mean cross"):
        p.address_of("crosss")
