"""A take survives SIGKILL, full disks, size limits and permission errors, and leaks nothing."""

from __future__ import annotations

import errno
import os
import re
import resource
import signal
import subprocess
import sys

import pytest

from puppeteer.mapping.space import mapping_space
from puppeteer.takes import format as fmt
from puppeteer.takes.reader import load_take, parse_take
from puppeteer.takes.recorder import TakeRecorder
from puppeteer.takes.writer import TakeWriter
from tests.takes_support import ROOT, FakeDisk, performance, run_cli, same_state

SIM = "sim:nanokontrol2?pattern=sweep"


def test_a_killed_recorder_leaves_a_take_that_loads_up_to_its_last_second(tmp_path):
    out = tmp_path / "killed.jsonl"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-m", "puppeteer", "record", "--input", SIM, "--out", str(out),
                             "--duration", "60"], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)
    on_disk = 0.0
    try:
        for line in proc.stdout:  # one progress line a second; wait for two seconds on disk
            m = re.search(r"on disk up to ([\d.]+) s", line)
            if m and float(m.group(1)) >= 1.5:
                on_disk = float(m.group(1))
                break
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(10)
        proc.stdout.close()
    assert proc.returncode == -signal.SIGKILL
    take = load_take(out)
    assert on_disk >= 1.5
    assert not take.complete and any("no end record" in p for p in take.problems)
    assert take.times[-1] >= on_disk                  # everything reported durable is there
    assert take.n_frames >= int(on_disk * 60) - 1
    assert not [p for p in take.problems if "missing" in p or "damaged" in p]
    assert len(take.events) > 0 and take.events[-1].frame <= take.n_frames
    assert take.values[:, take.targets.index("zygomatic_major_left")].max() > 0   # the sweep moved the face


def _recorder(space, disk, **kw):
    messages = []
    recorder = TakeRecorder(space, "disk.jsonl", opener=lambda path: disk, on_message=messages.append, **kw)
    assert recorder.start()
    return recorder, messages


def test_disk_full_is_one_line_the_show_goes_on_and_nothing_is_lost_when_space_returns():
    space = mapping_space()
    disk = FakeDisk(limit=6000)
    recorder, messages = _recorder(space, disk)
    expected = []
    for frame, state in performance(space, 200):
        recorder.on_frame(frame)          # never raises, never blocks
        expected.append(state)
    writer = recorder.writer
    assert writer.wait_until(lambda: "disk full" in writer.message, 5)
    assert len(disk.data) <= 6000
    disk.limit = 10 ** 9                  # space freed
    writer.retry_now()
    assert writer.wait_until(lambda: not writer.message, 5)
    recorder.stop()
    full = [m for m in messages if "disk full" in m]
    assert len(full) == 1 and "\n" not in full[0] and "show goes on" in full[0]
    assert any("writing again, nothing lost" in m for m in messages)
    take = parse_take(bytes(disk.data))
    assert take.complete and take.n_frames == 200 and not take.problems
    assert all(same_state(take.state(i), want) for i, want in enumerate(expected))


def test_a_disk_full_for_too_long_drops_frames_into_a_recorded_gap():
    space = mapping_space()
    disk = FakeDisk(limit=3000)
    recorder, messages = _recorder(space, disk, max_backlog=20000)
    writer = recorder.writer
    frames = list(performance(space, 300))
    for frame, _ in frames[:10]:
        recorder.on_frame(frame)
    assert writer.wait_until(lambda: "disk full" in writer.message, 5)
    for frame, _ in frames[10:]:
        recorder.on_frame(frame)
    assert writer.wait_until(lambda: writer.frames == 300, 5)
    assert any("dropping frames" in m for m in messages)
    disk.limit = 10 ** 9
    writer.retry_now()
    recorder.stop()
    take = parse_take(bytes(disk.data))
    (gap,) = take.gaps
    assert gap["frames"] > 0 and gap["reason"] == "disk full"
    assert take.n_frames + gap["frames"] == 300
    assert take.complete                    # the counts add up: nothing unaccounted for
    assert any(f"{gap['frames']} frames lost" in m for m in messages)


def test_permission_denied_mid_take_is_reported_and_the_take_ends_where_it_could():
    space = mapping_space()
    disk = FakeDisk(limit=8000, err=errno.EACCES)
    recorder, messages = _recorder(space, disk)
    for frame, _ in performance(space, 100):
        recorder.on_frame(frame)
    assert recorder.writer.wait_until(lambda: "permission denied" in recorder.writer.message, 5)
    recorder.stop()
    assert any("could not be written" in m for m in messages)
    take = parse_take(bytes(disk.data))
    assert 0 < take.n_frames < 100 and not take.complete


def test_a_take_that_cannot_be_created_is_one_line_and_recording_carries_on_without_it(tmp_path):
    space = mapping_space()
    recorder = TakeRecorder(space, "/sys/take.jsonl")
    assert not recorder.start()
    assert "permission denied" in recorder.message and "\n" not in recorder.message
    for frame, _ in performance(space, 3):
        recorder.on_frame(frame)       # a no-op, not an error
    assert not recorder.recording
    missing = TakeRecorder(space, tmp_path / "no" / "such" / "folder.jsonl")
    assert not missing.start() and "No such file" in missing.message


def test_the_record_command_under_a_file_size_limit_reports_once_and_runs_to_the_end(tmp_path):
    out = tmp_path / "limited.jsonl"

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (40000, 40000))

    done = run_cli("record", "--input", SIM, "--out", str(out), "--duration", "2", "--quiet", preexec=limit)
    assert done.returncode == 1 and "incomplete" in done.stdout, done.stderr   # the take is short
    lines = [line for line in done.stderr.splitlines() if "file size limit" in line]
    assert "show goes on" in lines[0] and len(lines) == 2 and "could not be written" in lines[1]
    frames = int(re.search(r"(\d+) frames", done.stdout).group(1))
    assert frames >= 100                    # the capture ran its two seconds
    take = load_take(out)
    assert 0 < take.n_frames < frames and os.path.getsize(out) <= 40000


def test_the_record_command_refuses_a_file_it_cannot_create(cli):
    done = cli("record", "--input", SIM, "--out", "/sys/take.jsonl", "--duration", "1")
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "permission denied" in done.stderr


def test_opening_and_closing_takes_leaks_no_file_or_thread(tmp_path):
    import threading
    space = mapping_space()
    fds = lambda: len(os.listdir("/proc/self/fd"))  # noqa: E731
    before_fds, before_threads = fds(), threading.active_count()
    for n in range(20):
        recorder = TakeRecorder(space, tmp_path / f"t{n}.jsonl")
        recorder.start()
        for frame, _ in performance(space, 5):
            recorder.on_frame(frame)
        recorder.stop()
    assert fds() == before_fds and threading.active_count() == before_threads
    assert all(load_take(tmp_path / f"t{n}.jsonl").complete for n in range(20))


def test_writer_close_with_nothing_put_still_writes_a_loadable_take(tmp_path):
    head = fmt.header(mapping_space(), 30)
    writer = TakeWriter(tmp_path / "e.jsonl", head)
    assert writer.close()
    take = load_take(tmp_path / "e.jsonl")
    assert take.complete and take.n_frames == 0


def test_an_existing_take_is_not_overwritten_unless_asked(tmp_path):
    path = tmp_path / "t.jsonl"
    path.write_text("precious")
    with pytest.raises(FileExistsError):
        TakeWriter(path, fmt.header(mapping_space(), 30))
    assert path.read_text() == "precious"
    TakeWriter(path, fmt.header(mapping_space(), 30), overwrite=True).close()
    assert load_take(path).complete


class HangingDisk(FakeDisk):
    """A disk whose write blocks until released (a hung network share)."""

    def __init__(self):
        super().__init__(10 ** 9)
        import threading
        self.release = threading.Event()
        self.entered = threading.Event()

    def write(self, chunk):
        self.entered.set()
        self.release.wait(10)
        return super().write(chunk)


def test_a_disk_that_hangs_in_write_never_blocks_the_frame_loop_nor_grows_memory():
    space = mapping_space()
    disk = HangingDisk()
    recorder = TakeRecorder(space, "hang.jsonl", opener=lambda path: disk)
    recorder.start()
    writer = recorder.writer
    writer.max_queue = 50
    assert disk.entered.wait(5)          # the header write hangs
    for frame, _ in performance(space, 200):
        recorder.on_frame(frame)         # returns at once although nothing is written
    assert len(writer._queue) <= 50
    disk.release.set()
    recorder.stop()
    take = parse_take(bytes(disk.data))
    assert take.complete and take.n_frames + sum(g["frames"] for g in take.gaps) == 200
    assert take.gaps and take.n_frames < 200


def test_junk_values_from_a_device_never_stop_a_take(tmp_path):
    import math

    from puppeteer.pipeline.frame import Frame
    from puppeteer.face.controls import FaceState
    from puppeteer.inputs.events import ControlEvent
    space = mapping_space()
    recorder = TakeRecorder(space, tmp_path / "junk.jsonl")
    recorder.start()
    state = FaceState(space)
    junk = [ControlEvent("dev", "x", float("nan"), float("inf"), 1.0), ControlEvent("dev", "y", b"\x01", 0.5, 1.0)]
    for i in range(3):
        recorder.on_frame(Frame(i, i / 60, state, junk if i == 1 else []))
    recorder.stop()
    take = load_take(tmp_path / "junk.jsonl")
    assert take.complete and take.n_frames == 3 and len(take.events) == 2
    assert math.isnan(take.events[0].event.value) and take.events[1].event.raw == "b'\\x01'"
