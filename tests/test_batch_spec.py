"""The batch spec and its designs (no GL): values, draws, Latin hypercube, skips, clips, ids, and
one FILE:LINE:COL line for every mistake."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from puppeteer.batch.design import expand, item_id
from puppeteer.batch.spec import read_spec
from puppeteer.cli.main import main
from puppeteer.configfile import ConfigError

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "batch"


def spec_file(tmp_path: Path, text: str, name: str = "spec.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def plan_of(tmp_path: Path, text: str):
    return expand(read_spec(spec_file(tmp_path, text)))


def test_a_grid_is_every_combination_with_both_ends_of_a_range(tmp_path):
    plan = plan_of(tmp_path, '[factors]\n"au:AU12" = { range = [0.0, 1.0], step = 0.1 }\n'
                             'view = ["front", "side"]\n')
    levels = sorted({i.factors["au:AU12"] for i in plan.items})
    assert levels == [round(0.1 * k, 12) for k in range(11)]
    assert len(plan.items) == 22
    assert {(i.factors["au:AU12"], i.factors["view"]) for i in plan.items} == \
        {(a, v) for a in levels for v in ("front", "side")}
    assert all(i.factors["size"] == "256x256" and i.factors["iris"] for i in plan.items)   # defaults filled


def test_a_range_whose_step_misses_the_top_stops_below_it(tmp_path):
    plan = plan_of(tmp_path, '[factors]\nintensity = { range = [0.0, 1.0], step = 0.35 }\n')
    assert [i.factors["intensity"] for i in plan.items] == [0.0, 0.35, 0.7]


def test_ids_come_from_the_factors_alone(tmp_path):
    a = plan_of(tmp_path, '[factors]\nview = ["front", "side"]\n"au:AU12" = [0.5]\n')
    b = plan_of(tmp_path, '[factors]\n"au:AU12" = 0.5\nview = ["side", "front"]\n')
    assert {i.id for i in a.items} == {i.id for i in b.items}
    assert len({i.id for i in a.items}) == 2
    changed = dict(a.items[0].factors, size="64x64")
    assert item_id(changed) != a.items[0].id


def test_a_background_has_one_spelling_and_every_item_has_one(tmp_path):
    upper = plan_of(tmp_path, '[factors]\nbackground = "#00FF00"\n')
    lower = plan_of(tmp_path, '[factors]\nbackground = "00ff00"\n')
    assert [i.id for i in upper.items] == [i.id for i in lower.items]
    assert upper.items[0].factors["background"] == "#00ff00"
    plain = plan_of(tmp_path, '[factors]\nview = "front"\n')
    assert plain.items[0].factors["background"] == "studio" and plain.items[0].id != upper.items[0].id


def test_skip_rules_leave_out_matching_items(tmp_path):
    plan = plan_of(tmp_path, '[factors]\n"au:AU12" = [0.0, 0.5, 1.0]\nview = ["front", "side"]\n'
                             '[[skip]]\nview = "side"\n"au:AU12" = { above = 0.4 }\n')
    kept = {(i.factors["view"], i.factors["au:AU12"]) for i in plan.items}
    assert kept == {("front", 0.0), ("front", 0.5), ("front", 1.0), ("side", 0.0)}
    assert plan.skipped == 2


def test_random_draws_are_seeded_and_in_range(tmp_path):
    text = '[batch]\ndesign = "random"\nsamples = 50\nseed = {}\n[factors]\n' \
           '"au:AU12" = {{ uniform = [0.2, 0.6] }}\nview = ["front", "side"]\n'
    a, b, c = (plan_of(tmp_path, text.format(s)) for s in (1, 1, 2))
    assert [i.factors for i in a.items] == [i.factors for i in b.items]
    assert [i.factors for i in a.items] != [i.factors for i in c.items]
    values = np.array([i.factors["au:AU12"] for i in a.items])
    assert values.min() >= 0.2 and values.max() <= 0.6 and values.std() > 0.05
    assert {i.factors["view"] for i in a.items} == {"front", "side"}


def test_a_latin_hypercube_puts_one_sample_in_every_stratum_of_every_factor(tmp_path):
    n = 40
    plan = plan_of(tmp_path, f'[batch]\ndesign = "random"\nsamples = {n}\nseed = 5\nlatin_hypercube = true\n'
                             '[factors]\n"au:AU1" = { uniform = [0.0, 1.0] }\n'
                             '"au:AU12" = { uniform = [0.0, 1.0] }\n')
    for name in ("au:AU1", "au:AU12"):
        strata = sorted(int(i.factors[name] * n) for i in plan.items)
        assert strata == list(range(n))
    plain = plan_of(tmp_path, f'[batch]\ndesign = "random"\nsamples = {n}\nseed = 5\n'
                              '[factors]\n"au:AU1" = { uniform = [0.0, 1.0] }\n')
    assert sorted(int(i.factors["au:AU1"] * n) for i in plain.items) != list(range(n))


def test_uniform_draws_in_a_grid(tmp_path):
    plan = plan_of(tmp_path, '[batch]\nseed = 3\n[factors]\ngaze_x = { uniform = [-0.5, 0.5], draws = 4 }\n'
                             'view = ["front", "side"]\n')
    assert len(plan.items) == 8
    assert len({i.factors["gaze_x"] for i in plan.items}) == 4


def test_a_list_design_shares_the_factors_table(tmp_path):
    plan = plan_of(tmp_path, '[batch]\ndesign = "list"\n[factors]\nsize = "64x64"\n'
                             '[[item]]\nexpression = "anger"\nintensity = 0.5\n'
                             '[[item]]\n"au:AU12" = 1\nview = "side"\n')
    assert [i.factors["size"] for i in plan.items] == ["64x64", "64x64"]
    assert plan.items[0].factors["expression"] == "anger" and plan.items[1].factors["au:AU12"] == 1.0


def test_a_clip_is_an_onset_apex_offset_ramp_of_frames(tmp_path):
    plan = plan_of(tmp_path, '[factors]\nexpression = ["happiness", "fear"]\n'
                             '[clip]\nonset = 4\napex = 2\noffset = 4\n')
    assert len(plan.items) == 20
    first = [i for i in plan.items if i.factors["expression"] == "happiness"]
    assert [i.ramp for i in first] == [0.0, 0.25, 0.5, 0.75, 1.0, 1.0, 0.75, 0.5, 0.25, 0.0]
    assert [i.frame for i in first] == list(range(10))
    assert len({i.id for i in plan.items}) == 20
    assert len({i.id.split("-")[0] for i in plan.items}) == 2


@pytest.mark.parametrize("name, count", [("au12_series.toml", 22), ("emotion_grid.toml", 75),
                                         ("random_aus.toml", 1000), ("smile_clip.toml", 30)])
def test_the_example_specs_read_and_expand(name, count):
    plan = expand(read_spec(EXAMPLES / name))
    assert len(plan.items) == count
    assert len({i.id for i in plan.items}) == count


BAD = [
    ('[factors]\nsmile = [0.5]\n', 2, "unknown factor 'smile'"),
    ('[factors]\n"au:AU99" = [0.5]\n', 2, "unknown action unit 'AU99'"),
    ('[factors]\n"au:AU12" = [0.5, 1.5]\n', 2, "1.5 is outside [0, 1]"),
    ('[factors]\nview = ["front", "back"]\n', 2, "unknown view 'back'"),
    ('[factors]\nsize = "big"\n', 2, "bad image size 'big'"),
    ('[batch]\ndesign = "sobol"\n', 2, "unknown design 'sobol'"),
    ('[batch]\ndesign = "random"\n[factors]\nview = "side"\n', 1, "missing key 'samples'"),
    ('[factors]\n"au:AU12" = { range = [0.0, 1.0] }\n', 2, "missing key 'step'"),
    ('[factors]\n"au:AU12" = { uniform = [0.0, 1.0] }\n', 2, "missing key 'draws'"),
    ('[factors]\nview = { range = [0, 1], step = 0.5 }\n', 2, "not a numeric range"),
    ('[factors]\nview = ["front", "front"]\n', 2, "listed twice"),
    ('[factors]\nview = "front"\n[[skip]]\nview = { above = 1 }\n', 4, "compare numbers"),
    ('[factors]\nview = "front"\n[clip]\nonset = 0\napex = 1\noffset = 2\n', 4, "outside"),
    ('[batch]\ndesign = "list"\n[factors]\nview = ["front", "side"]\n[[item]]\n"au:AU12" = 1\n', 4,
     "one value shared"),
    ('[factors]\nview = "front"\n[colour]\nx = 1\n', 3, "unknown table 'colour'"),
    ('[factors\nview = "front"\n', 1, "TOML syntax error"),
    ('[factors]\nbackground = ["studio", "checker"]\n', 2,
     "bad background 'checker'; valid: studio (the default gradient), transparent, or a colour as #rrggbb"),
    ('[factors]\nbackground = ["#00FF00", "00ff00"]\n', 2, "listed twice"),
]


@pytest.mark.parametrize("text, line, words", BAD)
def test_a_bad_spec_is_one_line_at_its_place(tmp_path, text, line, words):
    path = spec_file(tmp_path, text)
    with pytest.raises(ConfigError) as info:
        expand(read_spec(path))
    message = str(info.value)
    assert "\n" not in message
    assert re.match(rf"{re.escape(str(path))}:{line}:\d+: ", message), message
    assert words in message


def test_the_command_prints_one_line_and_exits_2_for_a_bad_spec(tmp_path, capsys):
    path = spec_file(tmp_path, '[factors]\nview = "front"\n"au:AU12" = "a lot"\n')
    out = tmp_path / "out"
    assert main(["batch", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and f"{path}:3:" in err and "expected a number" in err
    assert not out.exists()


@pytest.mark.parametrize("options, words", [
    (["--engine", "ray"], "unknown --engine 'ray'; valid: process, dask"),
    (["--engine", "dask"], "--engine dask needs --scheduler ADDR"),
    (["--scheduler", "tcp://127.0.0.1:8786"], "--scheduler and --gather are for --engine dask"),
    (["--workers", "-1"], "--workers -1: give 1 or more"),
    (["--limit", "0"], "--limit 0: give at least 1"),
])
def test_bad_options_are_one_line_and_exit_2(tmp_path, capsys, options, words):
    path = spec_file(tmp_path, '[factors]\nview = "front"\n')
    assert main(["batch", str(path), "--out", str(tmp_path / "out"), *options]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and words in err
    assert not (tmp_path / "out").exists()
