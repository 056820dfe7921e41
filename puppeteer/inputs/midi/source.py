"""The MIDI adapter: every input port matching a selector, read off the render thread.

Ports are opened through mido (python-rtmidi for real devices, the simulated backend for the
rest: the same calls either way). Messages arrive on the backend's callback thread, are stamped
there with time.monotonic() and handed to this source's reader thread, which decodes them (one
MidiDecoder per port) into ControlEvents. The reader also rescans the port list every
``rescan_interval`` seconds: a port that vanished is closed and marked lost, a matching port
that appears (a replug, or a new controller) is opened. When every port is gone the source as a
whole is lost and the base class retries ``_open``. Feedback requests from the main loop are
queued and sent from the reader thread, so a slow output never stalls a frame. Nothing a device
sends can raise out of here: junk is counted in ``bad``, ignored system messages in ``ignored``.
``intake`` accounts for every message delivered (``received``): ``decoded``, ``undecodable``,
``overrun`` (dropped for a newer one), ``port_closed`` (its port closed before it was read),
``left_at_close``.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import Counter, deque
from dataclasses import dataclass, field
from functools import partial
from typing import Any

from puppeteer.inputs import profiles
from puppeteer.inputs.events import ControlEvent, EventQueue
from puppeteer.inputs.midi import backend
from puppeteer.inputs.midi.decode import MidiDecoder
from puppeteer.inputs.midi.encode import value_messages
from puppeteer.inputs.select import selects
from puppeteer.inputs.source import DeviceLost, DeviceUnavailable, InputSource

log = logging.getLogger(__name__)


@dataclass
class _Port:
    name: str
    input: Any                     # the backend's (mido's) input port
    decoder: MidiDecoder
    profile: profiles.Profile | None
    output: Any = None             # its output port, if the device has one
    baseline: Counter = field(default_factory=Counter)  # the input's junk count when opened

    def bad(self) -> Counter:
        junk = Counter(getattr(self.input, "bad", None) or {})
        junk.subtract(self.baseline)
        return +junk + self.decoder.bad


class MidiSource(InputSource):
    """Reads all MIDI inputs whose name ``selector`` picks (see puppeteer.inputs.select)."""

    rescan_interval = 1.0
    max_backlog = 65536   # messages waiting for the reader; beyond it the oldest are dropped

    def __init__(self, queue: EventQueue, selector: str = "", backend_name: str | None = None,
                 feedback: bool = True, name: str | None = None) -> None:
        super().__init__(name or f"midi:{selector or '*'}", queue)
        self.selector = selector
        self.backend_name = backend_name
        self.feedback = feedback
        self.ignored: Counter[str] = Counter()
        self._own_bad: Counter[str] = Counter()
        self._retired_bad: Counter[str] = Counter()      # counts of ports closed since
        self._retired_ignored: Counter[str] = Counter()
        self._ports: dict[str, _Port] = {}
        self._status: dict[str, str] = {}
        self._incoming: deque = deque(maxlen=self.max_backlog)
        self._outgoing: deque = deque(maxlen=8192)
        self._cv = threading.Condition()
        self._next_scan = 0.0
        self._tallied: tuple = ()      # the counts' totals at the last _tally

    # -- InputSource hooks -----------------------------------------------------------------
    def _open(self) -> None:
        try:
            names = backend.input_names(self.backend_name)
        except backend.MidiUnavailable as exc:
            raise DeviceUnavailable(str(exc)) from None
        wanted = [n for n in names if selects(self.selector, n)]
        for name in wanted:
            self._open_port(name)
        if not self._ports:
            seen = ", ".join(names) or "none"
            raise DeviceUnavailable(f"no MIDI input matches {self.selector or '*'!r} (inputs: {seen})")
        self._next_scan = time.monotonic() + self.rescan_interval

    def _read(self, timeout: float) -> list[ControlEvent]:
        batch = self._wait(timeout)
        events: list[ControlEvent] = []
        intake = self.intake
        for port_name, msg, stamp in batch:
            port = self._ports.get(port_name)
            if port is None:        # arrived just before its port was closed (an unplug)
                intake["port_closed"] += 1
                continue
            try:
                events.extend(port.decoder.decode(msg, stamp))
                intake["decoded"] += 1
            except Exception:  # noqa: BLE001 - a message mido accepted but we cannot use: count, never crash
                self._own_bad["undecodable"] += 1
                intake["undecodable"] += 1
        now = time.monotonic()
        for port in self._ports.values():
            events.extend(port.decoder.flush(now))
        self._send_outgoing()
        if now >= self._next_scan:
            self._next_scan = now + self.rescan_interval
            self._rescan()
        self._tally()
        return events

    def _close(self) -> None:
        if self._stop.is_set():
            with self._cv:      # messages that arrived after the last read: never decoded
                self.intake["left_at_close"] += len(self._incoming)
                self._incoming.clear()
        for name in list(self._ports):
            self._close_port(name, "closed" if self._stop.is_set() else "lost")

    # -- public extras ---------------------------------------------------------------------
    def device_status(self) -> dict[str, str]:
        with self._cv:
            return dict(self._status) or {self.name: self.status}

    def send_feedback(self, device: str, control: str, value: float) -> bool:
        if not self.feedback:
            return False
        with self._cv:
            self._outgoing.append((device, control, value))
            self._cv.notify()
        return True

    def profile_of(self, device: str) -> profiles.Profile | None:
        port = self._ports.get(device)
        return port.profile if port else profiles.match_port(device)

    # -- ports -----------------------------------------------------------------------------
    def _open_port(self, name: str) -> None:
        try:
            inp = backend.open_input(name, partial(self._on_message, name), self.backend_name)
        except backend.MidiUnavailable as exc:
            log.info("%s", exc)
            self._own_bad["open_failed"] += 1
            return
        profile = profiles.match_port(name)
        self._ports[name] = _Port(name, inp, MidiDecoder(name), profile, self._open_output(name, profile),
                                  Counter(getattr(inp, "bad", None) or {}))
        with self._cv:
            self._status[name] = "connected"
        self._notify()

    def _open_output(self, name: str, profile: profiles.Profile | None):
        if not self.feedback:
            return None
        try:
            outs = backend.output_names(self.backend_name)
            pick = name if name in outs else next(
                (o for o in outs if profile and profile.matches_output(o)), None)
            return backend.open_output(pick, self.backend_name) if pick else None
        except backend.MidiUnavailable as exc:
            log.info("%s", exc)
            return None

    def _close_port(self, name: str, status: str) -> None:
        port = self._ports.pop(name, None)
        with self._cv:
            self._status[name] = status
        self._notify()
        if port is None:
            return
        self._retired_bad.update(port.bad())
        self._retired_ignored.update(port.decoder.ignored)
        for p in (port.input, port.output):
            try:
                if p is not None:
                    p.close()
            except Exception:  # closing a vanished port may fail in the backend; it is gone anyway
                log.debug("closing %s failed", name, exc_info=True)

    def _rescan(self) -> None:
        try:
            names = set(backend.input_names(self.backend_name))
        except backend.MidiUnavailable as exc:
            raise DeviceLost(str(exc)) from None
        for name in list(self._ports):
            if name not in names:
                self._close_port(name, "lost")
        for name in sorted(names - set(self._ports)):
            if selects(self.selector, name):
                self._open_port(name)
        if not self._ports:
            raise DeviceLost(f"every MIDI input matching {self.selector or '*'!r} is gone")

    # -- threads ---------------------------------------------------------------------------
    def _on_message(self, port_name: str, msg) -> None:
        """Backend callback thread: stamp and hand over, nothing else."""
        with self._cv:
            self.intake["received"] += 1
            if len(self._incoming) == self.max_backlog:
                self._own_bad["overrun"] += 1   # a flood faster than we decode: drop the oldest
                self.intake["overrun"] += 1
            self._incoming.append((port_name, msg, time.monotonic()))
            self._cv.notify()

    def _wait(self, timeout: float) -> list:
        deadlines = [d for p in self._ports.values() if (d := p.decoder.next_deadline()) is not None]
        if deadlines:
            timeout = max(0.0, min(timeout, min(deadlines) - time.monotonic()))
        with self._cv:
            if not self._incoming and not self._outgoing and timeout > 0:
                self._cv.wait(timeout)
            batch = list(self._incoming)
            self._incoming.clear()
        return batch

    def _send_outgoing(self) -> None:
        while self._outgoing:
            device, control, value = self._outgoing.popleft()
            port = self._ports.get(device)
            if port is None or port.output is None:
                continue
            spec = port.profile.control_at(control) if port.profile else None
            try:
                msgs = value_messages(control, value, spec.on if spec else 127, spec.off if spec else 0,
                                         button=bool(spec and spec.type in ("button", "pad")))
            except ValueError:
                self._own_bad["feedback_bad_address"] += 1
                continue
            try:
                for msg in msgs:
                    port.output.send(msg)
            except (OSError, ValueError):  # output vanished: stop feeding it until the replug
                self._own_bad["feedback_failed"] += 1
                port.output = None

    def _tally(self) -> None:
        # every count only grows, so while no total moved (nearly every read) nothing changed:
        # the sums are cheap, the Counter arithmetic below is not
        signature = (self._own_bad.total(), self._retired_bad.total(), self._retired_ignored.total(),
                     tuple((id(p), (getattr(p.input, "bad", None) or Counter()).total(), p.decoder.bad.total(),
                            p.decoder.ignored.total()) for p in self._ports.values()))
        if signature == self._tallied:
            return
        self._tallied = signature
        bad = self._own_bad + self._retired_bad
        ignored = Counter(self._retired_ignored)
        for port in self._ports.values():
            bad.update(port.bad())
            ignored.update(port.decoder.ignored)
        changed = bad != self.bad
        self.bad, self.ignored = bad, ignored
        if changed:
            self._notify()
