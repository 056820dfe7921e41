"""The command entry point: one-line errors, exit statuses, a reader that goes away."""

import subprocess
import sys

from puppeteer.cli.main import main


def test_unknown_command_is_one_line(capsys):
    try:
        code = main(["renderr"])
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "renderr" in err[0]


def test_closed_pipe_is_not_a_traceback():
    proc = subprocess.Popen([sys.executable, "-m", "puppeteer", "info"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    proc.stdout.close()          # gone before the command writes anything
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 0
    assert "Traceback" not in err
