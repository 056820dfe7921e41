"""Show files: the demo loads; every mistake is one line with file and line, never a traceback."""

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from puppeteer import resources
from puppeteer.app.show import Show, load_show
from puppeteer.inputs.resolve import resolve
from puppeteer.errors import UserError

DEMO = resources.config_path("shows", "demo.toml")

GOOD = '''title = "t"

[window]
size = "640x360"

[[device]]
url = "sim:nanokontrol2?pattern=sweep"

[presets.smile]
zygomatic_major_left = 0.8
'''


def write(tmp_path: Path, text: str | bytes, name: str = "show.toml") -> Path:
    p = tmp_path / name
    p.write_bytes(text if isinstance(text, bytes) else text.encode())
    return p


def test_demo_show_loads_with_its_devices_and_mappings():
    show = load_show(DEMO)
    assert show.path == DEMO and len(show.devices) == 2
    assert all(d.mapping is not None and d.mapping.exists() for d in show.devices)
    assert show.devices[0].mapping.parent == DEMO.parent                 # beside the show
    assert show.devices[1].mapping == resources.config_path("mappings", "sliderbox8.toml")
    assert list(show.presets) == ["smile", "surprise", "frown"]
    assert show.size == (1280, 720) and show.antialias.name == "fxaa" and show.scale == 1.0
    assert len(show.mapping_files()) == 2


def test_device_without_mapping_gets_the_profile_default(tmp_path):
    show = load_show(write(tmp_path, GOOD))
    assert show.devices[0].mapping == resources.config_path("mappings", "nanokontrol2.toml")
    assert show.size == (640, 360) and show.auto_blink and show.blink_seed == 0
    blinky = load_show(write(tmp_path, GOOD + "\n[blink]\nauto = false\nseed = 7\n", "b.toml"))
    assert not blinky.auto_blink and blinky.blink_seed == 7
    assert resolve("sim:gamepad").mapping == resources.config_path("mappings", "dualshock4.toml")
    assert resolve("osc:9000").mapping is None


BAD = [
    ('titel = "x"\n', 1, "did you mean title"),
    ('[window]\nsize = "big"\n', 2, "bad image size"),
    ('[window]\n\nmsaa = 3\n', 3, "valid: 0, 1, 2, 4"),
    ('[window]\naa = "smaa"\n', 2, "fxaa"),
    ('[window]\nscale = 2\n', 2, "scale"),
    ('[window]\nfullscreen = "yes"\n', 2, "true or false"),
    ('[[device]]\nurl = "nosuch:thing"\n', 2, "unknown input scheme"),
    ('[[device]]\n\nurl = "hid:054c:09cc?deadzone=0.1"\n', 3, "unknown option 'deadzone' in 'hid:054c:09cc?deadzone=0.1'"),
    ('[[device]]\nurl = "osc:9000?host=0"\n', 2, "ambiguous"),
    ('[[device]]\nlabel = "x"\n', 1, "needs url"),
    ('[[device]]\nurl = "sim:nanokontrol2"\nmapping = "missing.toml"\n', 3, "does not exist"),
    ('[[device]]\nurl = "sim:nanokontrol2"\n[presets.a]\nzygomatic_majr_left = 1\n', 4, "did you mean"),
    ('[[device]]\nurl = "sim:nanokontrol2"\n[presets.a]\njaw_open = 2\n', 4, "outside [0, 1]"),
    ('[[device]]\nurl = "sim:nanokontrol2"\n[keys]\n"1" = "presett:a"\n', 4, "unknown action"),
    ('[[device]]\nurl = "sim:nanokontrol2"\n[keys]\n"1" = "preset:nope"\n', 4, "unknown preset"),
    ('[[device]]\nurl = "sim:nanokontrol2"\n[keys]\n"hyper+1" = "neutral"\n', 4, "key modifier"),
    ('[[device]]\nurl = "sim:nanokontrol2"\n[overlay]\nvisble = true\n', 4, "did you mean visible"),
    ('device = 3\n', 1, "[[device]]"),
    ('[[device]]\nurl = "sim:nanokontrol2"\n[blink]\nauto = 1\n', 4, "true or false"),
    ('[[device]]\nurl = "sim:nanokontrol2"\n[blink]\nrate = 1\n', 4, "unknown key 'rate' in [blink]"),
    ('[window\nsize = 1\n', 1, "TOML syntax error"),
    ('[window]\nsize = "640x360"\n', 1, "nothing to perform with"),
]


@pytest.mark.parametrize("text, line, words", BAD)
def test_mistakes_are_one_line_with_file_and_line(tmp_path, text, line, words):
    path = write(tmp_path, text)
    with pytest.raises(UserError) as info:
        load_show(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}:{line}:"), message
    assert words in message


def test_binary_empty_huge_and_missing_files(tmp_path):
    cases = {"bin.toml": b"\x00\xff\xfe garbage", "empty.toml": b"  \n", "huge.toml": b"#" * (2 << 20)}
    for name, data in cases.items():
        with pytest.raises(UserError) as info:
            load_show(write(tmp_path, data, name))
        assert str(info.value).startswith(str(tmp_path / name)) and "\n" not in str(info.value)
    with pytest.raises(UserError, match="cannot read show file"):
        load_show(tmp_path / "absent.toml")


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cut=st.integers(0, len(GOOD)), junk=st.binary(max_size=12))
def test_truncated_or_corrupted_show_never_raises_anything_else(tmp_path, cut, junk):
    path = write(tmp_path, GOOD.encode()[:cut] + junk)
    try:
        assert isinstance(load_show(path), Show)
    except UserError as exc:
        assert "\n" not in str(exc) and str(exc).startswith(str(path))


def test_antialiasing_and_scale_of_a_show(tmp_path):
    assert load_show(write(tmp_path, GOOD)).antialias.name == "fxaa"           # the default
    msaa = load_show(write(tmp_path, GOOD.replace("[window]", "[window]\nmsaa = 4"), "m.toml"))
    assert (msaa.antialias.samples, msaa.antialias.fxaa) == (4, False)
    both = load_show(write(tmp_path, GOOD.replace("[window]", "[window]\naa = \"msaa2-fxaa\"\nscale = 0.75"), "a.toml"))
    assert (both.antialias.samples, both.antialias.fxaa, both.scale) == (2, True, 0.75)
    auto = load_show(write(tmp_path, GOOD.replace("[window]", "[window]\ndynamic_scale = true"), "d.toml"))
    assert auto.scale == "auto"
    with pytest.raises(UserError, match=r"d2.toml:5:1: .*aa or msaa, not both"):
        load_show(write(tmp_path, GOOD.replace("[window]", "[window]\nmsaa = 4\naa = \"fxaa\""), "d2.toml"))
