"""Outputs never touch the inputs or what puppeteer did not create (in-process CLI, tiny takes)."""

import os

import pytest

from puppeteer.cli.main import main
from puppeteer.outputs import replacing
from puppeteer.errors import UserError
from tests.takes_support import write_take


@pytest.fixture
def take(tmp_path):
    return write_take(tmp_path / "t.jsonl", {"jaw_open": [0.0, 0.5, 1.0]})


def export(*args):
    return main(["export", *map(str, args), "--quiet"])


@pytest.mark.parametrize("option", ["--csv", "--midi", "--video"])
def test_an_output_that_is_the_input_take_is_refused_and_the_take_kept(take, option, capsys):
    before = take.read_bytes()
    assert export(take, option, take) == 2
    assert "would overwrite the input" in capsys.readouterr().err
    assert take.read_bytes() == before


def test_the_same_take_through_another_path_or_a_hard_link_is_refused(take, capsys):
    os.link(take, take.parent / "alias.csv")
    assert export(take, "--csv", take.parent / "alias.csv") == 2
    assert export(take, "--csv", take.parent / "." / take.name) == 2
    assert capsys.readouterr().err.count("would overwrite the input") == 2


def test_an_existing_file_is_replaced_only_with_overwrite(take, tmp_path, capsys):
    out = tmp_path / "out.csv"
    out.write_text("precious")
    assert export(take, "--csv", out) == 2
    assert "exists; choose another name or add --overwrite" in capsys.readouterr().err
    assert out.read_text() == "precious"
    assert export(take, "--csv", out, "--overwrite") == 0
    assert out.read_text().startswith("time,")
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []   # no temp left


def test_an_existing_video_is_not_replaced_without_overwrite(take, tmp_path, capsys):
    out = tmp_path / "out.mp4"
    out.write_bytes(b"an earlier render")
    assert export(take, "--video", out, "--size", "64x48") == 2
    assert out.read_bytes() == b"an earlier render"


def test_a_link_planted_as_a_frame_is_not_followed(take, tmp_path, capsys):
    frames, victim = tmp_path / "frames", tmp_path / "victim.txt"
    frames.mkdir()
    victim.write_text("do not touch")
    (frames / "frame_00000.png").symlink_to(victim)
    assert export(take, "--frames", frames, "--size", "64x48") == 2
    assert "already holds frames" in capsys.readouterr().err
    assert export(take, "--frames", frames, "--size", "64x48", "--overwrite") == 0
    assert victim.read_text() == "do not touch"
    assert not (frames / "frame_00000.png").is_symlink()
    assert (frames / "frame_00000.png").read_bytes()[:4] == b"\x89PNG"


def test_an_output_that_is_a_link_is_refused(take, tmp_path, capsys):
    victim = tmp_path / "victim.csv"
    victim.write_text("do not touch")
    (tmp_path / "out.csv").symlink_to(victim)
    assert export(take, "--csv", tmp_path / "out.csv", "--overwrite") == 2
    assert "symbolic link" in capsys.readouterr().err and victim.read_text() == "do not touch"


def test_two_outputs_naming_one_file_are_refused(take, tmp_path, capsys):
    assert export(take, "--csv", tmp_path / "x.out", "--midi", tmp_path / "x.out") == 2
    assert "name the same file" in capsys.readouterr().err


def test_an_error_while_writing_leaves_no_half_written_file(tmp_path):
    out = tmp_path / "out.csv"
    out.write_text("old")
    with pytest.raises(RuntimeError):
        with replacing(out, overwrite=True) as tmp:
            tmp.write_text("half")
            raise RuntimeError("disk full")
    assert out.read_text() == "old" and list(tmp_path.iterdir()) == [out]


def test_replacing_refuses_a_missing_folder(tmp_path):
    with pytest.raises(UserError, match="does not exist"):
        with replacing(tmp_path / "no" / "out.csv"):
            pass


def rig(out, *extra):
    from tests.anymesh_support import MP_LANDMARKS, MP_OBJ
    return main(["rig", str(MP_OBJ), "--landmarks", str(MP_LANDMARKS), "--out", str(out), *extra])


def test_rig_out_into_a_folder_with_other_files_refuses_and_deletes_nothing(tmp_path, capsys):
    out = tmp_path / "work"
    out.mkdir()
    (out / "rig.json").write_text('{"format": "puppeteer-rigdir"}')
    (out / "notes.txt").write_text("mine")
    assert rig(out, "--overwrite") == 2
    assert "not a rig" in capsys.readouterr().err
    assert (out / "notes.txt").read_text() == "mine"


def test_rig_out_over_a_foreign_rig_json_refuses(tmp_path, capsys):
    out = tmp_path / "work"
    out.mkdir()
    (out / "rig.json").write_text('{"something": "else"}')
    assert rig(out, "--overwrite") == 2
    assert "not a rig" in capsys.readouterr().err


def test_rig_out_over_a_link_or_the_folder_of_its_input_refuses(tmp_path, capsys):
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "elsewhere")
    assert rig(tmp_path / "link") == 2
    from tests.anymesh_support import MP_OBJ
    assert rig(MP_OBJ.parent) == 2
    err = capsys.readouterr().err
    assert "symbolic link" in err and "holds the input" in err
