"""``puppeteer devices`` and ``puppeteer simulate`` as a user runs them."""

import pytest

from puppeteer.cli.main import main
from puppeteer.inputs.midi import backend


def test_devices_without_alsa_is_one_line_and_success(monkeypatch, capsys):
    monkeypatch.setattr(backend, "ALSA_SEQ", "/nonexistent/seq")
    monkeypatch.setattr(backend.sys, "platform", "linux")
    monkeypatch.delenv("MIDO_BACKEND", raising=False)
    assert main(["devices"]) == 0
    out, err = capsys.readouterr()
    midi = [line for line in out.splitlines() if not line.startswith(("HID", "SERIAL"))]  # other kinds list too
    assert midi == [backend.NO_ALSA.format(path="/nonexistent/seq")] and err == ""


def test_devices_lists_ports_with_their_profile(sim, monkeypatch, capsys):
    monkeypatch.setenv("MIDO_BACKEND", backend.SIM)
    sim.plug("MIDI Mix (test)")
    sim.plug("Mystery Synth", output=False)
    assert main(["devices", "--profiles"]) == 0
    out = capsys.readouterr().out
    assert "MIDI Mix (test)  [in/out]  profile midimix" in out
    assert "Mystery Synth  [in]  no profile" in out
    assert "profile nanokontrol2: Korg nanoKONTROL2" in out


def test_simulate_a_script_prints_the_mapped_muscles(tmp_path, capsys):
    script = tmp_path / "s.txt"
    script.write_text("0.0 fader1 0.0\n0.05 fader1 0.6\n0.1 fader1 1.0\n")
    assert main(["simulate", "nanokontrol2", "--pattern", "script", str(script), "--seconds", "1.5",
                 "--fps", "30"]) == 0
    out = capsys.readouterr().out
    assert "zygomatic_major_left=" in out and "zygomatic_major_right=" in out
    last = [line for line in out.splitlines() if "zygomatic_major_left=" in line][-1]
    assert float(last.split("zygomatic_major_left=")[1].split()[0]) > 0.5
    assert "done: 3 events" in out


@pytest.mark.parametrize("argv, words", [
    (["simulate", "nanokontrl2"], ["unknown device profile", "nanokontrol2"]),
    (["simulate", "nanokontrol2", "--pattern", "zigzag"], ["unknown pattern 'zigzag'", "sweep"]),
    (["simulate", "nanokontrol2", "--pattern", "script"], ["exactly one FILE"]),
    (["simulate", "nanokontrol2", "--mapping", "/nonexistent.toml"], ["cannot read mapping file"]),
])
def test_simulate_mistakes_are_one_line_exit_2(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and all(w in err for w in words)


def test_the_backend_follows_mido_backend_set_after_a_first_call(sim, monkeypatch):
    # a first call without MIDO_BACKEND must not pin rtmidi for the rest of the process
    monkeypatch.delenv("MIDO_BACKEND", raising=False)
    assert backend.get().name == backend.RTMIDI
    monkeypatch.setenv("MIDO_BACKEND", backend.SIM)
    sim.plug("Late Sim")
    assert backend.get().name == backend.SIM
    assert "Late Sim" in backend.input_names()
