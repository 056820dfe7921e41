"""Every loader of a TOML file, fed broken files: each gives one UserError line naming the file.

``LOADERS`` is the registry of every place in the package that reads a TOML file; a test checks
it against the package source, so a new loader cannot be left out. Each loader is fed copies of
a valid shipped file made broken in seven ways (truncated mid-value, binary, empty, a known key
of the wrong type, an unknown key, over the size limit, not UTF-8) and must raise a UserError
whose message is one line containing the file's path, and nothing else. Random byte mutations
(hypothesis) of a few files may load or fail, but only with a UserError.
"""

from __future__ import annotations

import re
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import puppeteer
from puppeteer import configfile, resources
from puppeteer.errors import UserError
from tests.anymesh_support import MP_LANDMARKS

PACKAGE = Path(puppeteer.__file__).parent


def _emotions(path: Path):
    from puppeteer.face import action_units, emotions, expressions
    from puppeteer.face.controls import default_space
    space = default_space()
    aus = action_units.load(resources.config_path("action_units.toml"), space)
    return emotions.load(path, expressions.targets(space, aus.names))


def _action_units(path: Path):
    from puppeteer.face import action_units
    from puppeteer.face.controls import default_space
    return action_units.load(path, default_space())


def _arkit(path: Path):
    from puppeteer.face import arkit
    from puppeteer.face.controls import default_space
    return arkit.load(path, default_space())


def _learn(path: Path):
    from puppeteer.face.controls import FaceState
    from puppeteer.inputs.events import ControlEvent
    from puppeteer.mapping.engine import MappingEngine
    from puppeteer.mapping.learn import Learner
    event = ControlEvent("nanoKONTROL2", "cc:1:0", 64, 0.5, 0.0, "cc")
    return Learner(MappingEngine(FaceState()), path).bind(event, "jaw_open", None)


def _show(path: Path):
    from puppeteer.app.show import load_show
    return load_show(path)


def _record_show(path: Path):
    from puppeteer.takes import show
    return show.load_show(path)   # record's reading of a show (the same reader as live's)


def _call(module: str, name: str) -> Callable[[Path], object]:
    def load(path: Path):
        import importlib
        return getattr(importlib.import_module(module), name)(path)
    return load


@dataclass(frozen=True)
class Loader:
    module: str                     # the module that reads the file (dotted name)
    load: Callable[[Path], object]
    sample: Path                    # a valid file it reads (files beside it are copied too)
    key: str                        # a key of the sample given a value of the wrong type
    empty_ok: bool = False          # an empty file is valid (MIDI learn writes into it)


def _config(*parts: str) -> Path:
    return resources.config_path(*parts)


LOADERS = {
    "muscles": Loader("puppeteer.face.muscles", _call("puppeteer.face.muscles", "load_muscles"),
                      _config("face", "muscles.toml"), "zone_angle"),
    "head": Loader("puppeteer.face.head", _call("puppeteer.face.head", "head_params"),
                   _config("face", "head.toml"), "blend"),
    "mouth": Loader("puppeteer.face.mouth_config", _call("puppeteer.face.mouth_config", "load"),
                    _config("face", "mouth.toml"), "reach"),
    "eyes": Loader("puppeteer.face.eyes", _call("puppeteer.face.eyes", "load_config"),
                   _config("face", "eyes.toml"), "radius"),
    "eyelids": Loader("puppeteer.face.eyelids.config", _call("puppeteer.face.eyelids.config", "load_config"),
                      _config("face", "eyelids.toml"), "lower_share"),
    "blink": Loader("puppeteer.face.blink", _call("puppeteer.face.blink", "load_timing"),
                    _config("face", "blink.toml"), "rate"),
    "controls": Loader("puppeteer.face.controls", _call("puppeteer.face.controls", "load_controls"),
                       _config("face", "controls.toml"), "kind"),
    "expressions": Loader("puppeteer.face.emotions", _emotions, _config("expressions.toml"), "emfacs"),
    "action_units": Loader("puppeteer.face.action_units", _action_units, _config("action_units.toml"), "name"),
    "arkit": Loader("puppeteer.face.arkit", _arkit, _config("arkit.toml"), "facs"),
    "mapping": Loader("puppeteer.mapping.loader", _call("puppeteer.mapping.loader", "load_mapping"),
                      _config("mappings", "nanokontrol2.toml"), "control"),
    "learn": Loader("puppeteer.mapping.learn", _learn, _config("mappings", "nanokontrol2.toml"), "control",
                    empty_ok=True),
    "profile": Loader("puppeteer.inputs.profiles", _call("puppeteer.inputs.profiles", "load_profile"),
                      resources.device_path("nanokontrol2.toml"), "title"),
    "hid_profile": Loader("puppeteer.inputs.hid.profile", _call("puppeteer.inputs.hid.profile", "load_profile"),
                          resources.device_path("dualsense.toml"), "ids"),
    "serial_profile": Loader("puppeteer.inputs.serial.profile",
                             _call("puppeteer.inputs.serial.profile", "load_profile"),
                             resources.device_path("sliderbox8.toml"), "baud"),
    "landmarks": Loader("puppeteer.face.anymesh.landmark_file",
                        _call("puppeteer.face.anymesh.landmark_file", "load_landmarks"),
                        MP_LANDMARKS, "nose_tip"),
    "show": Loader("puppeteer.app.show", _show, _config("shows", "demo.toml"), "url"),
    "record_show": Loader("puppeteer.takes.show", _record_show, _config("shows", "demo.toml"), "url"),
    "batch_spec": Loader("puppeteer.batch.spec", _call("puppeteer.batch.spec", "read_spec"),
                         Path(__file__).resolve().parents[1] / "examples" / "batch" / "au12_series.toml", "design"),
}


def _key_line(text: str, key: str) -> re.Match:
    found = re.search(rf"^{re.escape(key)}\s*=\s*(.*)$", text, re.MULTILINE)
    assert found, f"sample has no line {key} = ..."
    return found


def wrong_type(text: str, key: str) -> str:
    """The first ``key = value`` line with a value of another kind (a string becomes a number)."""
    found = _key_line(text, key)
    value = "123" if found.group(1).lstrip().startswith('"') else '"not the right kind"'
    return text[:found.start(1)] + value + text[found.end(1):]


def unknown_key(text: str, key: str) -> str:
    """An unknown key added in the table of the first ``key = ...`` line."""
    found = _key_line(text, key)
    return text[:found.end()] + "\nnot_a_key = 1" + text[found.end():]


def truncated(text: str) -> str:
    """Cut about halfway, just after the ``=`` of a key: the value is missing."""
    half = len(text) // 2
    at = text.find(" = ", half)
    at = at if at >= 0 else text.rfind(" = ")
    return text[:at + 3]


BROKEN: dict[str, Callable[[str, str], bytes]] = {
    "truncated": lambda text, key: truncated(text).encode(),
    "binary": lambda text, key: bytes(range(256)) * 8,
    "empty": lambda text, key: b"",
    "wrong_type": lambda text, key: wrong_type(text, key).encode(),
    "unknown_key": lambda text, key: unknown_key(text, key).encode(),
    "huge": lambda text, key: text.encode() + b"#" * configfile.MAX_BYTES,
    "not_utf8": lambda text, key: b"# caf\xe9 (latin-1)\n" + text.encode(),
}


def copy_sample(loader: Loader, folder: Path) -> Path:
    """The sample and its sibling files (a show's mappings) copied into ``folder``."""
    for sibling in loader.sample.parent.glob("*.toml"):
        shutil.copy(sibling, folder / sibling.name)
    return folder / loader.sample.name


def assert_one_line_user_error(load, path: Path) -> str:
    try:
        load(path)
    except UserError as exc:
        message = str(exc)
        assert "\n" not in message and str(path) in message, message
        return message
    raise AssertionError(f"{path} loaded without an error")


@pytest.mark.parametrize("name", sorted(LOADERS))
def test_the_valid_sample_loads(name, tmp_path):
    loader = LOADERS[name]
    assert loader.load(copy_sample(loader, tmp_path)) is not None


@pytest.mark.parametrize("broken", sorted(BROKEN))
@pytest.mark.parametrize("name", sorted(LOADERS))
def test_a_broken_file_is_one_user_error_line_naming_it(name, broken, tmp_path):
    loader = LOADERS[name]
    path = copy_sample(loader, tmp_path)
    path.write_bytes(BROKEN[broken](loader.sample.read_text(encoding="utf-8"), loader.key))
    if broken == "empty" and loader.empty_ok:
        assert loader.load(path) is not None and path.read_text(encoding="utf-8").strip()
        return
    message = assert_one_line_user_error(loader.load, path)
    assert re.match(rf"{re.escape(str(path))}(:\d+:\d+)?: ", message), message
    if broken in ("wrong_type", "unknown_key"):       # found after parsing: at the key's own line
        line = _key_line(path.read_text(encoding="utf-8"), loader.key if broken == "wrong_type" else "not_a_key")
        expected = path.read_text(encoding="utf-8")[:line.start()].count("\n") + 1
        assert message.startswith(f"{path}:{expected}:"), message
    if broken == "huge":
        assert str(configfile.MAX_BYTES) in message


def _reads_toml(source: str) -> bool:
    pattern = r"^\s*(import|from)\s+(tomllib|tomli|toml)\b|configfile\.(read|parse)\(|tomlkit\.(parse|load)"
    return bool(re.search(pattern, source, re.MULTILINE))


def test_the_registry_covers_every_module_that_reads_toml():
    readers = set()
    for path in PACKAGE.rglob("*.py"):
        module = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__")
        if not module.startswith("puppeteer.configfile") and _reads_toml(path.read_text(encoding="utf-8")):
            readers.add(module)
    assert readers, "the scan found no loader at all"
    assert readers <= {loader.module for loader in LOADERS.values()}, (
        f"modules read TOML without a LOADERS entry: {sorted(readers - {loader.module for loader in LOADERS.values()})}")


def test_only_configfile_parses_toml():
    users = [p.relative_to(PACKAGE) for p in PACKAGE.rglob("*.py")
             if re.search(r"^\s*(import|from)\s+(tomllib|tomli|toml)\b", p.read_text(encoding="utf-8"), re.MULTILINE)]
    assert users == [Path("configfile", "reader.py")]


MUTATED = ("mapping", "show", "blink", "eyes", "profile", "hid_profile", "muscles", "landmarks")
edits = st.lists(st.tuples(st.floats(0.0, 1.0), st.integers(0, 8), st.binary(max_size=6)), min_size=1, max_size=4)


@pytest.mark.parametrize("name", MUTATED)
@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(changes=edits)
def test_random_byte_mutations_only_ever_raise_user_errors(name, changes):
    loader = LOADERS[name]
    data = bytearray(loader.sample.read_bytes())
    for where, cut, new in changes:
        at = int(where * len(data))
        data[at:at + cut] = new
    with tempfile.TemporaryDirectory() as folder:
        path = copy_sample(loader, Path(folder))
        path.write_bytes(bytes(data))
        try:
            loader.load(path)
        except UserError as exc:
            assert "\n" not in str(exc) and str(path) in str(exc), str(exc)


VALUES = ('"text"', '""', "0", "-1", "-0.5", "1e400", "nan", "true", "[]", '[1, "a"]', "[[1, 2]]",
          "[0.0, 0.0, 0.0]", "{}", "{ a = 1 }", "99999999999999999999", '"cc:1:999"')


def _value_lines(text: str) -> list[int]:
    return [i for i, line in enumerate(text.splitlines()) if re.match(r"""^\s*[\w"'-]+\s*=\s*\S""", line)]


@pytest.mark.parametrize("name", sorted(set(LOADERS) - {"learn"}))
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_any_kind_of_value_at_any_key_is_loaded_or_one_user_error(name, data):
    loader = LOADERS[name]
    lines = loader.sample.read_text(encoding="utf-8").splitlines()
    i = data.draw(st.sampled_from(_value_lines("\n".join(lines))))
    key = lines[i].partition("=")[0]
    lines[i] = f"{key}= {data.draw(st.sampled_from(VALUES))}"
    with tempfile.TemporaryDirectory() as folder:
        path = copy_sample(loader, Path(folder))
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
        try:
            loader.load(path)
        except UserError as exc:
            assert "\n" not in str(exc) and str(path) in str(exc), str(exc)
