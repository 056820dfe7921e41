"""The soak in its CI length (about 60 s, the suite's one long test): the same script, in a process
of its own (its memory, threads and mounts are its own, and a window-less EGL context is all it
draws into), with real-time scheduling (``--realtime``; root in CI).

Asserted here: every target of the script that is about behaviour (every event of every device
applied or dropped with a reason, the devices at their rates, the take complete and loaded while
its disk was full, every fault drawn through, told on screen and recovered from, memory growth,
a clean close) and that the frame times are measured and reported consistently. The frame-time
target itself (no frame over 50 ms after the warm-up) is a speed target: the script checks it
(it prints "met" or "MISSED" and exits 1 on a miss) and the CI log shows its numbers (the
report test below prints them; ``.ci/run`` runs this suite with ``-rP``), but a test does not
assert it. The same code's 60-second soak had a p99 of 27-34 ms on this kind of machine in
December and a median of 63-77 ms on a host three times slower a week later; speed is compared
within one run against the previous main (docs/reliability.md), not against a fixed number.

A suite of its own (``-m soak``): the README's test command leaves it out, CI runs it as a second
step (.ci/run). The quick tests of the soak's parts are in the default suite (test_soak_*.py).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

from puppeteer import resources
from tools.soak.report import host_caused

pytestmark = pytest.mark.soak

ROOT = resources.folder("configs").parent
DURATION = 60


def _run(folder: Path):
    out = folder / "soak.json"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "soak.py"), "--duration", str(DURATION),
                           "--realtime", "10", "--json", str(out)],
                          capture_output=True, text=True, env=env, cwd=str(ROOT), timeout=DURATION + 120)
    return done, (json.loads(out.read_text()) if out.exists() else None)


FRAME_TARGET = "max frame time after warm-up"


@pytest.fixture(scope="module")
def soak(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("soak"))


def _own_over_50(result) -> list:
    """The frames over 50 ms (the script reports each as (ms, s the host stole inside it, s into
    the run, s the machine was paused inside it)) that the host did not cause: on this shared
    virtual machine the hypervisor now and then runs other guests for a large part of a second
    (21 s of steal in one 55 s run, every frame over 50 ms inside it) and pauses the whole machine
    for 10-40 ms about every 120 s, which no scheduling in the show can prevent; the soak measures
    both per frame (/proc/stat's steal, and a watcher process of the top real-time priority
    that wakes late only when no CPU could run it) and those frames are reported, not counted."""
    return [frame for frame in result["over_50"] if not host_caused(frame)]


def test_the_soak_meets_every_target_but_the_frame_time(soak):
    # Every target of the script but the frame time (a speed target: reported, see below). The
    # script's exit status says whether all were met, the frame time included.
    done, result = soak
    assert result is not None, done.stderr[-3000:]
    missed = [t for t in result["targets"] if not t["ok"]]
    assert {t["name"] for t in missed} <= {FRAME_TARGET}, (missed, done.stdout[-4000:])
    assert done.returncode == (1 if missed else 0)


def test_the_frame_times_are_measured_and_reported(soak):
    # What the frame-time target rests on is measured and reported consistently: every frame
    # after the warm-up is in the statistics, every frame over 50 ms is listed with the host's
    # steal and the machine's pause inside it, and the script's frame target says what the
    # numbers say. The numbers go to the CI log (``-rP``), as the report prints them.
    done, result = soak
    frames = result["frame_ms"]
    assert 0 < frames["count"] <= result["frames"]
    assert frames["median"] <= frames["p99"] <= frames["max"]
    assert frames["over"]["50"] == len(result["over_50"])
    assert all(len(frame) == 4 and frame[0] > 50.0 for frame in result["over_50"])
    target = next(t for t in result["targets"] if t["name"] == FRAME_TARGET)
    assert target["ok"] == (frames["max"] <= 50.0)
    own = _own_over_50(result)
    print("\n".join(line for line in done.stdout.splitlines()
                    if line.startswith(("soak:", "frames:", "median per frame:", "host steal", "machine pauses",
                                        "frames over 50 ms", "CPU by thread", "targets:"))))
    print(f"frames over 50 ms that the host did not cause: {len(own)}")


def test_every_event_of_every_device_is_applied_or_dropped_with_a_reason(soak):
    _, result = soak
    assert {ledger["kind"] for ledger in result["ledgers"]} == {"midi", "serial", "hid"}
    for ledger in result["ledgers"]:
        assert ledger["balanced"], ledger["checks"]
        assert ledger["emitted"] == ledger["applied"] + sum(ledger["dropped"].values())
        assert ledger["applied"] > 0.5 * ledger["emitted"]


def test_the_devices_ran_at_their_rates(soak):
    _, result = soak
    rates = {"midi": 1000, "serial": 500, "hid": 250}
    for ledger in result["ledgers"]:
        # every unit the device made, delivered or not (a replayed pad makes none while out)
        assert ledger["sent"] >= 0.85 * rates[ledger["kind"]] * (DURATION - 5), ledger
        assert ledger["sent"] == ledger["received"] + sum(ledger["wire_lost"].values())


def test_the_take_holds_every_frame_and_event_and_loaded_while_the_disk_was_full(soak):
    _, result = soak
    take = result["take"]
    assert take["loaded"] and take["complete"] and not take["problems"]
    assert take["frames"] == take["frames_drawn"] == result["frames"]
    assert take["events"] == take["events_drained"] and take["gap_frames"] == take["gap_events"] == 0
    full = [f for f in result["faults"] if f["name"] == "take disk full"]
    assert full and all(f["on_disk"] > 0 and "loaded up to the fault" in f["detail"] for f in full)


def test_every_fault_was_survived_told_and_recovered_from(soak):
    _, result = soak
    assert len(result["faults"]) == result["faults_planned"] >= 14
    unplugs = Counter(f["device"] for f in result["faults"] if f["name"].startswith("unplug"))
    assert unplugs == {"midi": 3, "serial": 3, "hid": 3}
    for fault in result["faults"]:
        assert fault["ok"] and fault["frames"] > 0 and fault["recovered"] is not None, fault
        assert not fault["missing"] and fault["messages"], fault


def test_closing_left_nothing_running_or_open(soak):
    _, result = soak
    assert result["close_s"] < 1.0 and result["threads_left"] == []
    assert result["fds_after"] <= result["fds_before"]
    assert abs(result["rss_end"] - result["rss_start"]) < 5 * 1024 * 1024
    assert Path(result["take"]["path"]).name.startswith("take-")
