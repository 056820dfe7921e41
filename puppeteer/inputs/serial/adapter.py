"""The serial slider-box input source (pyserial), with port discovery and reconnect.

``SerialSource`` is an InputSource. ``_open`` resolves the port (a path such as /dev/ttyACM0, a
pyserial URL such as ``loop://``, or a USB vendor/product ID through ``ports.find_port``), opens
it with ``serial.serial_for_url`` at the profile's baud rate and sends the protocol's greeting.
``_read`` waits at most ``read_timeout`` for bytes, feeds them to the protocol's packetizer and
emits an event for every channel whose value changed. Events name a channel by its address,
its number from 0 (the profile's ``[controls]`` give the names, ``slider1`` ...; ``name_of``). Junk is the packetizer's to count (its
``bad`` is this source's ``bad``); a failing read (cable pulled: EIO) is a lost device, reopened
by the base class when the port is back, with the last values held in between.

``intake`` counts ``bytes`` read, ``frames`` decoded and, of those, ``changed`` (at least one
event) and ``unchanged`` (every value as before: no event), and ``bytes_cut``: the start of a
frame held when the port was lost, whose rest went with the cable.
"""

from __future__ import annotations

import time

import serial

from puppeteer.inputs.events import ControlEvent, EventQueue
from puppeteer.inputs.serial.ports import find_port
from puppeteer.inputs.serial.profile import SerialProfile, make_packetizer
from puppeteer.inputs.source import DeviceLost, DeviceUnavailable, InputSource
from puppeteer.inputs.waitable import WaitableStatus

READ_CHUNK = 4096


class SerialSource(WaitableStatus, InputSource):
    """Events from one serial slider box; see the module docstring."""

    def __init__(self, queue: EventQueue, port: str | None, profile: SerialProfile,
                 serial_number: str | None = None, name: str | None = None) -> None:
        super().__init__(name or profile.name, queue)
        self.port, self.profile, self.serial_number = port, profile, serial_number
        self.packetizer = make_packetizer(profile.protocol, profile.channels, profile.low, profile.high)
        self.bad = self.packetizer.bad
        self.values: dict[int, float] = {}
        self.device_path = ""
        self._serial: serial.SerialBase | None = None

    def name_of(self, address: str) -> str:
        return self.profile.channel_name(int(address))

    def _resolve(self) -> str:
        if self.port:
            return self.port
        if not self.profile.ids:
            raise DeviceUnavailable(f"{self.profile.name}: no port given and the profile has no USB ids")
        found = find_port(self.profile.ids, self.serial_number)
        if found is None:
            wanted = ", ".join(f"{v:04x}:{p:04x}" for v, p in self.profile.ids)
            raise DeviceUnavailable(f"no serial port with USB id {wanted} (is the box plugged in?)")
        return found.device

    def _open(self) -> None:
        path = self._resolve()
        try:
            port = serial.serial_for_url(path, baudrate=self.profile.baud, timeout=self.read_timeout)
        except (serial.SerialException, OSError, ValueError) as exc:
            raise DeviceUnavailable(f"cannot open serial port {path}: {_reason(exc)}") from None
        try:
            greeting = self.packetizer.greeting()
            if greeting:
                port.write(greeting)
        except (serial.SerialException, OSError) as exc:
            port.close()
            raise DeviceUnavailable(f"serial port {path}: {_reason(exc)}") from None
        self.intake["bytes_cut"] += getattr(self.packetizer, "buffered", 0)
        self.packetizer.reset()
        self._serial, self.device_path = port, path

    def _read(self, timeout: float) -> list[ControlEvent]:
        port = self._serial
        assert port is not None                 # _read runs only after _open
        try:
            if port.timeout != timeout:     # pyserial reconfigures the port (tcsetattr) on every set
                port.timeout = timeout
            data = port.read(max(1, min(READ_CHUNK, port.in_waiting)))
            if len(data) == 1 and port.in_waiting:
                # the wait ended on the first byte of a write; the rest of it is there already:
                # take it in this read, so one USB packet is one pass, not two
                data += port.read(min(READ_CHUNK - 1, port.in_waiting))
        except (serial.SerialException, OSError, TypeError) as exc:
            # TypeError: pyserial's posix read on a descriptor closed under it
            raise DeviceLost(f"serial port {self.device_path}: {_reason(exc)}") from None
        if not data:
            return []
        now = time.monotonic()
        intake = self.intake
        intake["bytes"] += len(data)
        out: list[ControlEvent] = []
        for frame in self.packetizer.feed(data):
            items = frame.items() if isinstance(frame, dict) else enumerate(frame)
            before = len(out)
            for index, value in items:
                if self.values.get(index) != value:
                    self.values[index] = value
                    raw = value * self.profile.high if self.profile.protocol != "numbers" else \
                        self.profile.low + value * (self.profile.high - self.profile.low)
                    out.append(ControlEvent(self.name, str(index), raw, value, now, kind="slider"))
            intake["frames"] += 1
            intake["changed" if len(out) > before else "unchanged"] += 1
        return out

    def _close(self) -> None:
        if self._serial is not None:
            port, self._serial = self._serial, None
            port.close()


def _reason(exc: Exception) -> str:
    text = str(exc).strip() or type(exc).__name__
    return text.splitlines()[0]
