"""Config files: NaN and infinity refused wherever they are, and the key-position scan linear."""

import pytest

from puppeteer.configfile.positions import Positions
from puppeteer.configfile.reader import parse
from puppeteer.errors import UserError
from puppeteer.mapping.spec import OPTIONS


@pytest.mark.parametrize("text, where", [
    ("[a]\ngamma = nan\n", "2:1: a.gamma"),
    ("[a]\nx = 1\ngain = -inf\n", "3:1: a.gain"),
    ("v = [1.0, [2.0, inf]]\n", "1:1: v[2][2]"),
    ("[[m]]\nk = 1\n[[m]]\nk = { z = +nan }\n", "4:"),
])
def test_a_non_finite_value_anywhere_is_refused_at_its_line(text, where):
    with pytest.raises(UserError, match="expected a finite number") as err:
        parse(text, "f.toml")
    assert where in str(err.value)


@pytest.mark.parametrize("name", ["gamma", "slew", "deadzone", "step"])
def test_mapping_options_refuse_nan_and_inf_even_when_given_in_code(name):
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError, match="finite"):
            OPTIONS[name].check(bad)


def test_key_positions_of_hostile_lines_are_found_in_linear_time():
    # each took seconds to minutes before (a long header of spaces was cubic: 33 s at 2,000)
    texts = ["[" + " " * 2000 + "a\n", "[" + ".".join(["a"] * 20000) + "]\nx = 1\n",
             "[a" + " " * 2000 + "a\n", "[" + "a" * 128_000 + "]\nx = 1\n"]
    for text in texts:
        Positions(text)        # a regression hangs the suite visibly; no timing assertion here
    deep = Positions("[" + ".".join(["a"] * 100) + "]\nx = 1\n")
    assert deep.of(("a",) * 100 + ("x",)) == (1, 1)
