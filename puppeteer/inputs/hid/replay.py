"""A HID backend that replays hid-recorder files, so recorded pads work like plugged-in ones.

The Linux HID tools' ``hid-recorder /dev/hidrawN > pad.txt`` writes a text file: ``#`` comments,
``D:`` device index, ``R: <length> <descriptor bytes in hex>``, ``N:`` name, ``P:`` physical path,
``I: <bus> <vendor> <product>`` (hex), and one ``E: <seconds.micros> <length> <report hex>`` line
per input report. ``ReplayBackend`` reads such files and offers hidapi's device interface
(see ``backend.py``): ``enumerate`` lists the recorded devices, ``open_path`` opens one, and
``read`` hands out its reports at their recorded times (``speed`` 1 is real time, 0 as fast as
the reader asks).

For tests of unplugging, ``unplug(path)`` makes the open device's reads fail and new opens fail
until ``replug(path)``, as a pulled USB cable does. ``fail_reads(seconds)`` makes every read fail
for a while with the device still listed and openable, as a pad with a flaky connection does
(hidapi's ``read error``). ``delivered`` counts the reports handed out.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from puppeteer.errors import UserError
from puppeteer.inputs.hid.descriptor import DescriptorError, parse


@dataclass
class Recording:
    """One device of a hid-recorder file."""

    descriptor: bytes = b""
    name: str = ""
    phys: str = ""
    bus: int = 3
    vendor_id: int = 0
    product_id: int = 0
    events: list[tuple[float, bytes]] = field(default_factory=list)


def _hex_bytes(text: str, where: str) -> tuple[int, bytes]:
    parts = text.split()
    try:
        length = int(parts[0])
        data = bytes(int(p, 16) for p in parts[1:])
    except (ValueError, IndexError):
        raise UserError(f"{where}: expected '<length> <hex bytes>'") from None
    if length != len(data):
        raise UserError(f"{where}: length {length} but {len(data)} bytes follow")
    return length, data


def _ids(rest: str, where: str) -> tuple[int, int, int]:
    """An ``I:`` line's ``<bus> <vendor> <product>`` (hex)."""
    try:
        bus, vendor, product = (int(p, 16) for p in rest.split())
    except ValueError:
        raise UserError(f"{where}: expected 'I: <bus> <vendor> <product>' in hex") from None
    return bus, vendor, product


def recorded_ids(path: str | Path) -> tuple[int, int] | None:
    """The (vendor, product) of a hid-recorder file's first ``I:`` line, read without parsing
    the reports (a long take is not read to learn what pad it is); None when the file cannot
    be read or has no usable ``I:`` line (opening it says why)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as file:
            for number, line in enumerate(file, 1):
                if line.startswith("I:"):
                    return _ids(line[2:].strip(), f"{path}:{number}")[1:]
                if line.startswith("E:"):
                    return None
    except (OSError, UserError):
        return None
    return None


def parse_recording(text: str, source: str = "recording") -> list[Recording]:
    """Parse hid-recorder text into one Recording per device index."""
    devices: dict[int, Recording] = {}
    current = 0
    for number, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        tag, _, rest = line.partition(":")
        rest = rest.strip()
        where = f"{source}:{number}"
        rec = devices.setdefault(current, Recording())
        if tag == "D":
            try:
                current = int(rest)
            except ValueError:
                raise UserError(f"{where}: bad device index {rest!r}") from None
            devices.setdefault(current, Recording())
        elif tag == "R":
            rec.descriptor = _hex_bytes(rest, where)[1]
        elif tag == "N":
            rec.name = rest
        elif tag == "P":
            rec.phys = rest
        elif tag == "I":
            rec.bus, rec.vendor_id, rec.product_id = _ids(rest, where)
        elif tag == "E":
            stamp, _, payload = rest.partition(" ")
            try:
                seconds = float(stamp)
            except ValueError:
                raise UserError(f"{where}: bad timestamp {stamp!r}") from None
            rec.events.append((seconds, _hex_bytes(payload, where)[1]))
        else:
            raise UserError(f"{where}: unknown line type {tag!r}; valid: D, R, N, P, I, E, #")
    out = [r for _, r in sorted(devices.items()) if r.descriptor]
    if not out:
        raise UserError(f"{source}: no 'R:' report descriptor line; is this a hid-recorder file?")
    return out


class ReplayDevice:
    """An open recorded device with hidapi's device methods."""

    def __init__(self, backend: "ReplayBackend", path: bytes, recording: Recording) -> None:
        self._backend, self._path, self._rec = backend, path, recording
        self._next = 0
        self._start = time.monotonic()
        self._closed = threading.Event()
        self._blocking = True

    def get_report_descriptor(self, max_length: int = 4096) -> list[int]:
        self._check()
        return list(self._rec.descriptor[:max_length])

    def get_product_string(self) -> str:
        return self._rec.name

    def set_nonblocking(self, flag) -> int:
        self._blocking = not flag
        return 0

    def read(self, max_length: int, timeout_ms: int = 0) -> list[int]:
        self._check()
        events = self._rec.events
        if self._next >= len(events):
            if not self._backend.loop or not events:
                self._wait(timeout_ms / 1000.0)
                self._check()
                return []
            self._next, self._start = 0, time.monotonic()
        stamp, report = events[self._next]
        due = self._start + (stamp - events[0][0]) / self._backend.speed if self._backend.speed else 0.0
        delay = due - time.monotonic()
        if delay > 0:
            if delay > timeout_ms / 1000.0:
                self._wait(timeout_ms / 1000.0)
                self._check()
                return []
            self._wait(delay)
            self._check()
        self._next += 1
        self._backend.delivered += 1
        return list(report[:max_length])

    def close(self) -> None:
        self._closed.set()

    def _wait(self, seconds: float) -> None:
        # waits on an event that unplug and close set, so a pulled cable ends the wait at once
        if seconds > 0:
            self._backend.changed(self._path).wait(seconds)

    def _check(self) -> None:
        if self._closed.is_set():
            raise ValueError("read from a closed device")
        if self._backend.is_unplugged(self._path):
            raise OSError("read error (device unplugged)")
        if time.monotonic() < self._backend.failing_until:
            raise OSError("read error")


class ReplayBackend:
    """Recorded HID devices from hid-recorder files; see the module docstring."""

    name = "replay"

    def __init__(self, *files: str | Path, speed: float = 1.0, loop: bool = False) -> None:
        self.speed, self.loop = float(speed), loop
        self._devices: dict[bytes, Recording] = {}
        self._unplugged: set[bytes] = set()
        self.delivered = 0
        self.failing_until = 0.0
        self._events: dict[bytes, threading.Event] = {}
        for file in files:
            path = Path(file)
            try:
                text = path.read_text(encoding="utf-8")
            except OSError as exc:
                raise UserError(f"cannot read HID recording {path}: {exc.strerror}") from None
            for i, rec in enumerate(parse_recording(text, str(path))):
                key = f"replay:{path}#{i}".encode()
                self._devices[key] = rec
                self._events[key] = threading.Event()

    def enumerate(self) -> list[dict]:
        out = []
        for path, rec in self._devices.items():
            if path in self._unplugged:
                continue
            try:
                apps = parse(rec.descriptor).applications
            except DescriptorError:
                apps = []
            page, usage = (apps[0] >> 16, apps[0] & 0xFFFF) if apps else (0, 0)
            out.append({"path": path, "vendor_id": rec.vendor_id, "product_id": rec.product_id,
                        "serial_number": "", "release_number": 0, "product_string": rec.name,
                        "manufacturer_string": "", "usage_page": page, "usage": usage,
                        "interface_number": 0, "bus_type": rec.bus})
        return out

    def open_path(self, path: bytes) -> ReplayDevice:
        if path not in self._devices or path in self._unplugged:
            raise OSError("open failed")
        return ReplayDevice(self, path, self._devices[path])

    # -- simulated cable -----------------------------------------------------------------
    def paths(self) -> list[bytes]:
        return list(self._devices)

    def unplug(self, path: bytes | None = None) -> None:
        for p in [path] if path else list(self._devices):
            self._unplugged.add(p)
            self._events[p].set()

    def replug(self, path: bytes | None = None) -> None:
        for p in [path] if path else list(self._devices):
            self._unplugged.discard(p)
            self._events[p] = threading.Event()

    def fail_reads(self, seconds: float) -> None:
        """Every read of every device fails for ``seconds`` from now (the device stays listed)."""
        self.failing_until = time.monotonic() + seconds

    def is_unplugged(self, path: bytes) -> bool:
        return path in self._unplugged

    def changed(self, path: bytes) -> threading.Event:
        return self._events[path]
