"""A mido backend of simulated MIDI devices: ``mido.Backend("puppeteer.inputs.midi.simbackend")``.

mido loads a backend by module name; a backend only has to provide ``Input``, ``Output`` and
``get_devices``. This one provides ports of virtual devices that live on an in-process bus, so the
adapter opens, lists, reads and loses them through exactly the calls it uses with python-rtmidi.
A device is driven by raw bytes (``send_bytes``), which go through a ByteStream and mido's Parser
as a driver's would, so running status, 14-bit pairs, SysEx and junk are exercised at byte level.
Unplugging removes the device from ``get_devices`` (as ALSA does) and makes its outputs fail;
plugging it back brings it back under the same name. What the app sends to a device (feedback)
is kept in ``SimDevice.received``.

The bus is module state because mido instantiates ports by name alone; ``reset()`` empties it.
"""

from __future__ import annotations

import threading
from collections import Counter, deque

import mido
from mido import ports

from puppeteer.inputs.midi.bytestream import ByteStream

_lock = threading.RLock()
_devices: dict[str, "SimDevice"] = {}


class SimDevice:
    """One simulated controller with an input side (what it sends) and an optional output side."""

    def __init__(self, name: str, output: bool = True, max_sysex: int = 4096) -> None:
        self.name = name
        self.output = output
        self.stream = ByteStream(max_sysex)
        self.plugged = False
        self.received: deque[mido.Message] = deque(maxlen=4096)
        self.sent: Counter[str] = Counter()
        self._inputs: list[Input] = []
        self._got = threading.Condition(threading.Lock())

    @property
    def bad(self) -> Counter[str]:
        return self.stream.bad

    def send_bytes(self, data) -> int:
        """Put raw bytes on the wire; returns the number of messages they completed.

        ``sent`` counts each completed message once: ``delivered`` (to at least one open
        input), ``unplugged`` (the cable was out) or ``no_listener`` (plugged, no port open yet).
        """
        with _lock:
            messages = self.stream.feed(data)
            listeners = list(self._inputs) if self.plugged else []
            if messages:
                self.sent["sent"] += len(messages)
                fate = "delivered" if listeners else ("no_listener" if self.plugged else "unplugged")
                self.sent[fate] += len(messages)
        for port in listeners:
            port._deliver(messages)
        return len(messages)

    def send(self, *messages: mido.Message) -> int:
        return self.send_bytes(b"".join(bytes(m.bytes()) for m in messages))

    def plug(self) -> "SimDevice":
        with _lock:
            _devices[self.name] = self
            self.plugged = True
        return self

    def unplug(self) -> None:
        with _lock:
            if _devices.get(self.name) is self:
                del _devices[self.name]
            self.plugged = False

    def wait_received(self, count: int, timeout: float = 2.0) -> bool:
        """Block until ``count`` messages have reached the device's output side (tests)."""
        with self._got:
            return self._got.wait_for(lambda: len(self.received) >= count, timeout)

    def _receive(self, msg: mido.Message) -> None:
        with self._got:
            self.received.append(msg)
            self._got.notify_all()


def plug(name: str, output: bool = True, max_sysex: int = 4096) -> SimDevice:
    """Create (or re-plug) a simulated device under ``name`` and return it."""
    with _lock:
        dev = _devices.get(name) or SimDevice(name, output, max_sysex)
    return dev.plug()


def reset() -> None:
    """Unplug every simulated device."""
    with _lock:
        for dev in list(_devices.values()):
            dev.unplug()


def _find(name: str | None, want_output: bool) -> SimDevice:
    with _lock:
        candidates = [d for d in _devices.values() if d.output or not want_output]
        if not name and candidates:
            return candidates[0]
        for dev in candidates:
            if dev.name == name:
                return dev
    raise OSError(f"unknown port {name!r}")


# -- the mido backend interface ------------------------------------------------------------
def get_devices(**_kwargs) -> list[dict]:
    with _lock:
        return [{"name": d.name, "is_input": True, "is_output": d.output} for d in _devices.values()]


class Input(ports.BaseInput):
    """Input port of a simulated device; delivers to a callback or to ``receive``/``poll``."""

    name: str | None         # mido's port name: the one asked for, then the device's

    def _open(self, callback=None, virtual=False, **_kwargs) -> None:
        if virtual:
            raise OSError("the simulated backend has no virtual ports")
        self._device = _find(self.name, want_output=False)
        self.name = self._device.name
        self._device_type = "puppeteer-sim"
        self.callback = callback
        with _lock:
            self._device._inputs.append(self)

    @property
    def bad(self) -> Counter[str]:
        """Junk counted on this device's byte stream."""
        return self._device.bad

    def _deliver(self, messages: list[mido.Message]) -> None:
        callback = self.callback
        if callback is not None:
            for msg in messages:
                callback(msg)
        elif getattr(self, "_messages", None) is not None:  # None only while mido is opening it
            with self._lock:
                self._messages.extend(messages)

    def _close(self) -> None:
        with _lock:
            if self in self._device._inputs:
                self._device._inputs.remove(self)


class Output(ports.BaseOutput):
    """Output port of a simulated device; sending fails once the device is unplugged."""

    name: str | None

    def _open(self, virtual=False, **_kwargs) -> None:
        if virtual:
            raise OSError("the simulated backend has no virtual ports")
        self._device = _find(self.name, want_output=True)
        self.name = self._device.name
        self._device_type = "puppeteer-sim"

    def _send(self, msg: mido.Message) -> None:
        if not self._device.plugged:
            raise OSError(f"port {self.name!r} is gone")
        self._device._receive(msg)
