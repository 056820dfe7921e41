"""The soak's parts on their own: the fault schedule, the ledgers catching a lost event, the
fillable take disk, and the accounting and fault hooks it added to the adapters."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections import Counter
from types import SimpleNamespace

import pytest

from puppeteer import resources
from puppeteer.inputs.events import ControlEvent, EventQueue
from tools.soak import faults
from tools.soak.disk import HookDisk
from tools.soak.ledger import hid_ledger
from tools.soak.rig import without_record_action

ROOT = resources.folder("configs").parent


def test_every_schedule_unplugs_each_device_three_times_and_runs_every_other_fault():
    for duration in (60, 600):
        plan = faults.schedule(duration, warmup=5, tail=6)
        starts = [at for at, _ in plan]
        assert starts == sorted(starts) and starts[0] >= 5 and starts[-1] < duration - 6
        unplugs = Counter(f.device for _, f in plan if isinstance(f, faults.Unplug))
        rounds = len(plan) // len(faults.cycle())
        assert unplugs == {"midi": 3 * rounds, "serial": 3 * rounds, "hid": 3 * rounds}
        kinds = {type(f) for _, f in plan}
        assert {faults.SerialGarbage, faults.SysexFlood, faults.HidReadErrors, faults.BrokenMapping,
                faults.DiskFull} <= kinds
    assert len(faults.schedule(600, 5, 6)) > len(faults.schedule(60, 5, 6))


def test_the_soak_mappings_cannot_stop_the_take():
    shipped = resources.config_path("mappings", "dualshock4.toml").read_text()
    assert 'action = "record"' in shipped
    kept = without_record_action(shipped)
    assert 'action = "record"' not in kept and kept.count("[[map]]") == shipped.count("[[map]]") - 1


class _Engine:
    def __init__(self):
        self.by_device = {}

    def step(self, events):
        for ev in events:
            self.by_device.setdefault(ev.device, Counter())["matched"] += 1


def _hid_source(emitted, reports):
    return SimpleNamespace(emitted=Counter({"pad": emitted}), events=emitted, bad=Counter(),
                           intake=Counter(reports=reports, changed=reports),
                           backend=SimpleNamespace(delivered=reports))


def _event():
    return ControlEvent("pad", "x", 1, 1.0, time.monotonic())


def test_a_ledger_balances_with_drops_counted_and_catches_an_event_gone_missing():
    queue, engine = EventQueue(maxlen=2), _Engine()
    for _ in range(3):
        queue.put(_event())                          # one dropped: the queue holds two
    engine.step(queue.drain())
    queue.put(_event())                              # still queued at the end
    ledger = hid_ledger("hid", _hid_source(4, 4), queue, engine)
    assert ledger.balanced and ledger.dropped["queue full"] == 1 and ledger.dropped["queued at exit"] == 1
    assert ledger.applied == 2
    lost = hid_ledger("hid", _hid_source(5, 4), queue, engine)     # an event nobody counted
    assert not lost.balanced and any("events emitted" in f for f in lost.failures())
    unread = hid_ledger("hid", SimpleNamespace(**{**vars(_hid_source(4, 4)), "backend": SimpleNamespace(delivered=6)}),
                        queue, engine)
    assert not unread.balanced and any("reports handed out" in f for f in unread.failures())


def test_the_hook_disk_refuses_writes_while_full_and_the_take_writer_catches_up(tmp_path):
    from puppeteer.takes.reader import load_take
    from puppeteer.takes.writer import TakeWriter
    disk = HookDisk(tmp_path)
    writer = TakeWriter(tmp_path / "t.jsonl", {"type": "header", "format": "puppeteer-take", "version": 1,
                                                "targets": ["a"]}, opener=disk.opener)
    disk.fill()
    for i in range(3):
        writer.put({"type": "frame", "i": i, "t": i / 30, "v": [0.5]})
    assert writer.wait_until(lambda: "disk full" in writer.message, 5.0)
    disk.free()
    writer.retry_now()
    assert writer.wait_until(lambda: not writer.message and writer.backlog == 0, 5.0)
    assert writer.close()
    take = load_take(tmp_path / "t.jsonl")
    assert take.complete and len(take.times) == 3


def test_hid_read_errors_lose_the_pad_while_it_stays_listed():
    from puppeteer.inputs.hid.replay import ReplayBackend
    backend = ReplayBackend(resources.device_path("recordings", "dualshock4-demo.txt"), speed=0)
    path = backend.enumerate()[0]["path"]
    device = backend.open_path(path)
    assert device.read(64)
    backend.fail_reads(60.0)
    with pytest.raises(OSError, match="read error"):
        device.read(64)
    assert backend.enumerate() and backend.open_path(path)     # still there, as a flaky pad is
    backend.failing_until = 0.0
    assert device.read(64) and backend.delivered == 2


def test_the_hid_adapter_feeds_every_report_it_reads_past_the_drain_limit(sim):
    from puppeteer.inputs.hid import adapter
    from puppeteer.inputs.hid.adapter import HidSource
    from puppeteer.inputs.hid.replay import ReplayBackend
    backend = ReplayBackend(resources.device_path("recordings", "dualshock4-demo.txt"), speed=0, loop=True)
    source = HidSource(EventQueue(), "*", backend=backend)
    source._open()
    for _ in range(3):
        source._read(0.01)
    assert source.intake["reports"] == backend.delivered == 3 * adapter.DRAIN_LIMIT
    assert source.intake["reports"] == sum(source.intake[k] for k in ("changed", "unchanged", "ignored", "junk"))


def test_the_slider_box_counts_every_frame_by_what_became_of_it():
    from puppeteer.inputs.serial.simulator import SliderBoxSimulator
    box = SliderBoxSimulator(pattern=None)
    box.plug()
    try:
        assert box.send([0.5] * 8) == "sent"
        box.write(b"\x00\x01")
        box.unplug()
        assert box.send([0.5] * 8) == "unplugged"
        assert box.counts == {"sent": 1, "unplugged": 1}
        assert box.bytes_sent == 19 + 2 and box.bytes_raw == 2
    finally:
        box.stop()


def test_frames_sent_in_one_write_are_each_counted_when_the_line_fills_mid_packet():
    from puppeteer.inputs.serial.framed import encode
    from puppeteer.inputs.serial.simulator import SliderBoxSimulator
    box = SliderBoxSimulator(pattern=None)
    box.plug()
    size = len(encode([0] * 8))
    try:
        packets = 0
        while box.counts["line_full"] == 0:          # nobody reads: the pty fills up
            box.send_many([[0.25] * 8, [0.75] * 8, [0.5] * 8])
            packets += 1
        assert box.counts["sent"] + box.counts["line_full"] == 3 * packets
        assert box.bytes_sent == box.counts["sent"] * size + box.bytes_partial
        assert 0 <= box.bytes_partial < size
        box.unplug()
        box.send_many([[0.5] * 8] * 4)
        assert box.counts["unplugged"] == 4
    finally:
        box.stop()


def test_junk_and_sysex_floods_are_said_on_screen_at_most_once_a_second():
    from puppeteer.app.devices import Device, DeviceSet
    from puppeteer.app.messages import Messages
    from puppeteer.app.show import DeviceSpec
    messages = Messages()
    devices = DeviceSet(EventQueue(), None, messages)
    source = SimpleNamespace(bad=Counter(), ignored=Counter(), status="connected", message="")
    devices.devices = [Device(DeviceSpec("sim:x", None, "box"), source, last_status="connected")]
    source.bad["garbage_bytes"] = 100
    source.bad["partial_line"] = 1                   # expected on every open: not junk
    devices.check(now=10.0)
    line = messages.get("junk:sim:x").text
    assert line.startswith("box: 100 bad input ignored") and "partial_line" not in line
    source.ignored["sysex"] = 40
    devices.check(now=10.5)                          # within the second: not yet
    assert "SysEx" not in messages.get("junk:sim:x").text
    devices.check(now=11.1)
    assert messages.get("junk:sim:x").text == "box: 40 SysEx messages ignored"


TMPFS_PROBE = """
import errno, os, sys
from pathlib import Path
from tools.soak.disk import TmpfsDisk, private_mounts
assert private_mounts()
disk = TmpfsDisk(Path(sys.argv[1]), size=1 << 20)
take = open(disk.folder / "take.jsonl", "wb", buffering=0)
take.write(b"x" * 50000)
disk.fill()
try:
    for _ in range(30):      # a short write may first fill the last free page
        take.write(b"y" * 100000)
    print("wrote while full")
except OSError as e:
    print("full:", errno.errorcode[e.errno])
disk.free()
take.write(b"z" * 100000)
take.close()
print("size", os.path.getsize(disk.folder / "take.jsonl"))
disk.close()
print("mounted after close", os.path.ismount(disk.folder))
"""


@pytest.mark.skipif(os.geteuid() != 0, reason="mounting a tmpfs needs root (the CI container is root)")
def test_the_tmpfs_take_disk_fills_with_the_kernels_enospc_and_frees_again(tmp_path):
    # mount(2) through ctypes, in a process of its own: the mount namespace is unshared before any
    # thread starts, and the mounts vanish with the process
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    env = dict(os.environ, PYTHONPATH=str(root))
    done = subprocess.run([sys.executable, "-c", TMPFS_PROBE, str(tmp_path / "disk")], env=env,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "full: ENOSPC"
    assert int(lines[1].split()[1]) >= 150000    # what was written before the fault and after it
    assert lines[2] == "mounted after close False"
    assert not (tmp_path / "disk" / "take.jsonl").exists()   # it lived on the tmpfs only


def test_a_schedule_of_only_one_fault_repeats_it_and_names_are_read_either_way():
    plan = faults.schedule(150, 5, 6, only=("broken mapping file",))
    assert len(plan) >= 15 and {f.name for _, f in plan} == {"broken mapping file"}
    starts = [t for t, _ in plan]
    assert starts == sorted(starts) and starts[0] >= 5 and starts[-1] <= 150 - 6
    assert faults.fault_name("broken-mapping-file") == "broken mapping file"
    assert faults.fault_name(" Unplug  MIDI ") == "unplug midi"
    assert faults.fault_name("broken-mapping") is None
    assert "take disk full" in faults.fault_names() and len(set(faults.fault_names())) == len(faults.fault_names())


def test_an_unknown_fault_for_only_is_one_line_naming_the_faults():
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "soak.py"), "--disk", "hook", "--only", "unplug-usb"],
                          capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=60)
    assert done.returncode == 2
    err = done.stderr.strip().splitlines()
    assert len(err) == 1 and "'unplug-usb'" in err[0] and "broken-mapping-file" in err[0] and "unplug-midi" in err[0]
