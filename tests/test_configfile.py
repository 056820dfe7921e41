"""puppeteer.configfile: the shared reader, its FILE:LINE:COL lines, key positions and typed access."""

from __future__ import annotations

import math
import re
import tomllib

import pytest

from puppeteer import configfile, resources
from puppeteer.configfile import ConfigError, Positions
from puppeteer.errors import UserError

TEXT = """\
# a comment
title = "rig"
size.width = 3            # a dotted key
"quoted key" = 1

[lips]
grid = [24, 6]
curve = [
  [0.0, 0.1],             # a continuation line that looks like a header
  [1.0, 1.0],
]
doc = \"\"\"
[not.a.table]
\"\"\"
reach = 1.2

[controls]
fader1 = { address = "cc:1:0", type = "fader" }

[[map]]
control = "a"

[[map]]
control = "b"
[map.extra]
level = 0.5
"""


def line_col(text: str, needle: str, occurrence: int = 0) -> tuple[int, int]:
    at = [m.start() for m in re.finditer(re.escape(needle), text)][occurrence]
    return text.count("\n", 0, at) + 1, at - (text.rfind("\n", 0, at) + 1) + 1


def write(tmp_path, data: bytes | str, name: str = "c.toml"):
    path = tmp_path / name
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    return path


def error(fn, *args, **kwargs) -> str:
    with pytest.raises(ConfigError) as info:
        fn(*args, **kwargs)
    message = str(info.value)
    assert isinstance(info.value, UserError) and "\n" not in message
    return message


def test_positions_of_keys_tables_and_entries():
    where = Positions(TEXT)
    assert where.of(("title",)) == line_col(TEXT, "title")
    assert where.of(("size", "width")) == line_col(TEXT, "size.width")
    assert where.of(("quoted key",)) == line_col(TEXT, '"quoted key"')
    assert where.of(("lips",)) == line_col(TEXT, "[lips]")
    assert where.of(("lips", "reach")) == line_col(TEXT, "reach")
    assert where.of(("not", "a", "table")) == (1, 1)          # inside a string, not a header
    assert where.of(("controls", "fader1", "type")) == line_col(TEXT, "type =")
    assert where.of(("map", 0, "control")) == line_col(TEXT, "control =", 0)
    assert where.of(("map", 1, "control")) == line_col(TEXT, "control =", 1)
    assert where.of(("map", 1, "extra", "level")) == line_col(TEXT, "level")
    assert where.of(("lips", "nope")) == line_col(TEXT, "[lips]")  # falls back to the table
    assert tomllib.loads(TEXT)["lips"]["reach"] == 1.2               # the sample is valid TOML


@pytest.mark.parametrize("text, bad", [
    ("a = 1\nb = \n", "\n"),
    ("a = 1\n[table\nc = 2\n", "\n"),
    ('a = "x\n', "\n"),
    ("a = 1\na = 2\n", "a = 2"),
])
def test_syntax_errors_carry_tomllibs_line_and_column(tmp_path, text, bad):
    path = write(tmp_path, text)
    message = error(configfile.read, path)
    try:
        tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        line, col = re.search(r"line (\d+), column (\d+)", str(exc)).groups()
    assert message.startswith(f"{path}:{line}:{col}: TOML syntax error: ")
    assert "(at line" not in message


def test_an_error_at_the_end_of_the_document_points_there(tmp_path):
    text = "a = 1\nb = [1, 2"
    message = error(configfile.read, write(tmp_path, text))
    lines = text.splitlines()
    assert f":{len(lines)}:{len(lines[-1]) + 1}: TOML syntax error" in message and "end of the file" in message


def test_whole_file_problems(tmp_path):
    assert "cannot read mapping file" in error(configfile.read, tmp_path / "absent.toml", "mapping file")
    assert "cannot read" in error(configfile.read, tmp_path)                     # a folder
    huge = write(tmp_path, b"#" * (configfile.MAX_BYTES + 1))
    assert error(configfile.read, huge).startswith(f"{huge}: too big") and str(configfile.MAX_BYTES) in error(
        configfile.read, huge)
    assert error(configfile.parse, "#" * (configfile.MAX_BYTES + 1), "t.toml").startswith("t.toml: too big")
    text = b"a = 1\nb = 'caf\xe9'\n"
    message = error(configfile.read, write(tmp_path, text))
    column = text.splitlines()[1].index(0xE9) + 1
    assert f":2:{column}: not UTF-8" in message
    nul = b"a = 1\n\x00\x01\x02"
    assert ":2:1: binary data" in error(configfile.read, write(tmp_path, nul))
    for empty in (b"", b"  \n\n", b"# only a comment\n"):
        message = error(configfile.read, write(tmp_path, empty), "show file", "it needs a device")
        assert ":1:1: empty show file" in message and message.endswith("; it needs a device")
    assert configfile.read(write(tmp_path, b""), allow_empty=True).data == {}


def test_a_byte_order_mark_is_accepted(tmp_path):
    assert configfile.read(write(tmp_path, "\ufeffa = 1\n")).data == {"a": 1}


def test_messages_are_one_line_whatever_they_hold(tmp_path):
    exc = ConfigError(tmp_path / "x.toml", "two\nlines\r\nhere", 3, 4)
    assert str(exc) == f"{tmp_path / 'x.toml'}:3:4: two lines here"
    assert str(ConfigError("x.toml", "whole file")) == "x.toml: whole file"


def doc_of(text: str):
    return configfile.parse(text, "t.toml")


def test_typed_access_names_file_line_key_and_value():
    doc = doc_of('rate = "fast"\n[eye]\nradius = -1\nsides = [1, 2]\nname = 3\nflag = 1\ncount = 2.5\n')
    top, eye = doc.root, doc.root.table("eye")
    assert error(top.number, "rate") == "t.toml:1:1: rate: expected a number, got 'fast' (a string)"
    assert error(eye.number, "radius", above=0.0).startswith("t.toml:3:1: eye.radius: -1 must be greater than 0")
    assert error(eye.number, "radius", 0.0, 1.0).endswith("-1 is outside [0, 1]")
    assert "expected a list of 3 numbers" in error(eye.numbers, "sides", 3)
    assert error(eye.string, "name").startswith("t.toml:5:1: eye.name: expected a string, got 3")
    assert "expected true or false" in error(eye.boolean, "flag")
    assert "expected a whole number" in error(eye.integer, "count")
    assert error(eye.number, "missing").startswith("t.toml:2:1: missing key 'missing' in [eye]")
    assert eye.number("missing", default=0.5) == 0.5
    assert "missing table [gone]" in error(top.table, "gone")
    assert top.table("gone", {}).data == {}


def test_numbers_must_be_finite():
    # refused when the file is read, at the value's line, whatever key reads it later
    for text, line in (("a = nan\n", 1), ("x = 1\nb = inf\n", 2), ("c = [1.0, -inf]\n", 1)):
        with pytest.raises(ConfigError, match="finite") as info:
            doc_of(text)
        assert str(info.value).startswith(f"t.toml:{line}:")


def test_unknown_and_missing_keys_name_the_table_and_the_choices():
    doc = doc_of("[lips]\ngird = [1, 2]\n")
    message = error(doc.root.table("lips").check_keys, ("grid", "reach"))
    assert message.startswith("t.toml:2:1: unknown key 'gird' in [lips]; did you mean grid?")
    assert message.endswith("valid: grid, reach")
    doc = doc_of("[lips]\nreach = 1\n")
    message = error(doc.root.table("lips").check_keys, ("grid", "reach"), required=("grid",))
    assert message.startswith("t.toml:1:1: missing key 'grid' in [lips]")


def test_arrays_of_tables_are_counted_from_one_in_messages():
    doc = doc_of('[[device]]\nurl = "a"\n[[device]]\nurl = 5\n')
    devices = doc.root.array("device")
    assert error(devices[1].string, "url").startswith("t.toml:4:1: device[2].url: expected a string")
    assert "expected [[device]] tables" in error(doc_of("device = [1]\n").root.array, "device")


def test_conform_checks_a_copy_against_the_shape_of_a_reference():
    reference = {"a": {"x": 1.0, "n": 3, "pts": [[0.0, 1.0]], "v": [1.0, 2.0], "s": "txt"}}
    good = doc_of('[a]\nx = 2\nn = 4\npts = [[1.0, 2.0], [3, 4]]\nv = [0.0, 0.5]\ns = "other"\n')
    configfile.conform(good.root, reference)
    for bad, words in [('x = "2"', "a.x: expected a number"), ("n = 4.5", "a.n: expected a whole number"),
                       ("pts = [[1.0]]", "expected lists of 2 values"), ("v = [1.0]", "expected a list of 2"),
                       ("s = 1", "expected a string"), ("x = nan", "finite"), ("extra = 1", "unknown key 'extra'")]:
        key = bad.split()[0]
        text = re.sub(rf"^{key} = .*$", bad, good.text, flags=re.MULTILINE) if key != "extra" else good.text + bad
        with pytest.raises(ConfigError, match=re.escape(words)):
            configfile.conform(doc_of(text).root, reference)
    with pytest.raises(ConfigError, match=re.escape(f"a.n: {10**20} is outside [1, {configfile.MAX_COUNT}]")):
        configfile.conform(doc_of(good.text.replace("n = 4", f"n = {10**20}")).root, reference)
    with pytest.raises(ConfigError, match="missing key 'x'"):
        configfile.conform(doc_of("[a]\nn = 1\n").root, reference)


def test_check_number_bounds():
    fail = lambda message: ValueError(message)  # noqa: E731
    assert configfile.check_number(0.5, 0.0, 1.0, None, fail) == 0.5
    with pytest.raises(ValueError, match="outside"):
        configfile.check_number(2, 0.0, 1.0, None, fail)
    with pytest.raises(ValueError, match="greater than 0"):
        configfile.check_number(0.0, -math.inf, math.inf, 0.0, fail)
    with pytest.raises(ValueError, match="expected a number"):
        configfile.check_number(True, 0.0, 1.0, None, fail)


def _leaves(data, path=()):
    """Every key path of parsed TOML, arrays of tables entered (index), other arrays as leaves."""
    for key, value in data.items():
        here = path + (key,)
        yield here
        if isinstance(value, dict):
            yield from _leaves(value, here)
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for i, item in enumerate(value):
                yield from _leaves(item, here + (i,))


SHIPPED = sorted(p for folder in ("configs", "devices") for p in resources.folder(folder).rglob("*.toml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_key_of_every_shipped_file_is_placed_on_its_own_line(path):
    text = path.read_text(encoding="utf-8")
    where, lines = Positions(text), text.splitlines()
    for keypath in _leaves(tomllib.loads(text)):
        line, col = where.of(keypath)
        name = keypath[-1]
        assert keypath in where.at, keypath
        assert lines[line - 1][col - 1:].lstrip("[\"'").startswith(str(name)) or (
            f"{name} =" in lines[line - 1] or f'"{name}"' in lines[line - 1] or f"[{name}" in lines[line - 1]
            or f".{name}" in lines[line - 1]), (keypath, line, lines[line - 1])
