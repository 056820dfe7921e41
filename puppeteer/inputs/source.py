"""The base class of every input source (MIDI port, HID pad, serial box, OSC server, simulator).

Template method, as mido's ports: the public ``start``/``stop``/``status`` own the reader thread,
the connection state and the counters; a subclass implements only

- ``_open()``: connect to the device; raise DeviceUnavailable if it is not there (yet),
- ``_read(timeout)``: return the events that arrived within about ``timeout`` seconds (possibly
  none); raise DeviceLost when the device went away,
- ``_close()``: release it (called after a loss too; must not raise).

Any other exception from ``_open`` or ``_read`` (a parser bug, a device nobody foresaw) is
logged with its traceback, counted in ``bad['reader_error']`` and treated as a loss: the status
says "lost" with the reason, so the overlay never shows "connected" over a dead reader.

The thread reconnects after a loss every ``reconnect_interval`` seconds, so unplugging and
replugging a controller mid-show needs nothing from the performer. Junk from a device is the
subclass's to count in ``self.bad`` (never raise for it). Nothing here blocks the main loop.

Every reader keeps to a CPU budget (``max_duty``), and to a much smaller one (``junk_duty``)
while its recent reads were all junk: the base tells that from ``bad`` growing while no event
came, so a flood of junk costs its reader and not the frame; the first event ends it.

Accounting: ``events`` counts every event handed to the queue and ``emitted`` the same by the
``device`` the events carry; a subclass counts what came off the wire in its own units
(messages, frames, reports) in ``intake``, with every unit that produced no event under a
reason (``unchanged``, ``junk``, ...), so a soak can check that nothing vanished unnoticed.

Optional overrides: ``device_status()`` for a source that reads several devices (all MIDI ports
matching a pattern), so the mapping layer can hold or ease exactly the lost device's controls;
``send_feedback()`` for devices that can show values. ``wait_until(predicate, timeout)`` lets
tests and headless tools wait for a status without sleeping; subclasses call ``_notify()``
when something a caller may wait for changes.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import Counter

from puppeteer.inputs.events import ControlEvent, EventQueue

log = logging.getLogger(__name__)


class DeviceUnavailable(Exception):
    """The device cannot be opened now (absent, busy, subsystem missing)."""


class DeviceLost(Exception):
    """The device went away while open (unplugged, read error)."""


class InputSource:
    """Base of all input sources; see the module docstring for the subclass contract."""

    #: how the source's state reads in ``status``: connecting, connected, lost, closed
    reconnect_interval = 0.5
    read_timeout = 0.02
    #: the share of one core's time a reader may spend in ``_read`` on average (a token bucket:
    #: ``max_duty`` seconds of CPU per second of wall time, up to ``burst`` seconds saved up).
    #: Past it the thread pauses, releasing the interpreter lock, until its budget is back. A
    #: device's real traffic costs far less and is never paused; a flood of junk is shed by the
    #: kernel's buffers instead of starving the frame loop (two busy readers made it 10x slower)
    max_duty = 0.1
    burst = 0.02
    #: a reader whose last ``junk_reads`` reads all rejected something and delivered no event (a
    #: flood, a babbling cable) keeps to ``junk_duty`` instead, so junk costs its reader and not
    #: the frame; the first read that delivers an event gives the whole ``max_duty`` back. What
    #: it does not read meanwhile is the kernel's to drop (counted where the kernel says so: OSC)
    junk_duty = 0.01
    junk_reads = 8

    def __init__(self, name: str, queue: EventQueue) -> None:
        self.name = name
        self.queue = queue
        self.status = "connecting"
        self.message = ""
        self.events = 0
        self.emitted: Counter[str] = Counter()
        self.intake: Counter[str] = Counter()
        self.bad: Counter[str] = Counter()
        self.losses = 0
        self.paused = 0.0             # seconds the reader paused to keep within its duty
        self.junk_streak = 0          # reads in a row that rejected something and delivered nothing
        self.junk_spells = 0          # times the reader fell back to ``junk_duty``
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._status_lock = threading.Lock()
        self._changed = threading.Condition()
        self._waiting = 0             # wait_until callers now: the reader wakes them after each read

    # -- public API ------------------------------------------------------------------------
    def start(self) -> "InputSource":
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, name=f"input:{self.name}", daemon=True)
            self._thread.start()
        return self

    def stop(self, timeout: float = 1.0) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout)
            self._thread = None
        self._set_status("closed")

    def __enter__(self) -> "InputSource":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    @property
    def alive(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def device_status(self) -> dict[str, str]:
        """Status of each device this source reads, by the name its events carry in ``device``.

        A source that reads several devices (all MIDI ports matching a pattern) reports each one,
        so the mapping layer can hold or ease exactly the controls of a device that was lost.
        """
        return {self.name: self.status}

    def send_feedback(self, device: str, control: str, value: float) -> bool:
        """Show ``value`` (0..1) on ``control`` of ``device`` if the source can (LED rings,
        motor faders). Must never block the caller; returns False when the source has no way to
        show values. The default source cannot."""
        return False

    def emit(self, event: ControlEvent) -> None:
        """Queue one event (subclasses may call this from ``_read`` instead of returning)."""
        self.events += 1
        self.emitted[event.device] += 1
        self.queue.put(event)

    def emit_all(self, events) -> None:
        """Queue what one read produced as one burst: one lock and one wake-up for the lot, not
        one an event (a pad report is several events, a MIDI packet several messages)."""
        if not isinstance(events, list):
            events = list(events)
        if events:
            self.events += len(events)
            self.emitted.update(ev.device for ev in events)
            self.queue.put_many(events)

    # -- subclass hooks --------------------------------------------------------------------
    def _open(self) -> None:
        raise NotImplementedError

    def _read(self, timeout: float) -> list[ControlEvent]:
        raise NotImplementedError

    def _close(self) -> None:
        pass

    # -- the reader thread -----------------------------------------------------------------
    def _set_status(self, status: str, message: str = "") -> None:
        with self._status_lock:
            if status != self.status or message != self.message:
                if status == "lost" and self.status == "connected":
                    self.losses += 1
                self.status, self.message = status, message
                log.info("input %s: %s %s", self.name, status, message)
        self._notify()

    def _notify(self) -> None:
        """Wake ``wait_until`` callers: status, device status or counters changed."""
        with self._changed:
            self._changed.notify_all()

    def wait_until(self, predicate, timeout: float) -> bool:
        """Block until ``predicate()`` is true (re-checked on every change) or ``timeout``.

        For tests and headless tools that must wait for 'connected' or 'lost' without sleeping,
        or for the counters (events, bad, reads): while anyone waits, the reader wakes them after
        every read, so a wait for the last events ends when they arrive, not at ``timeout``.
        """
        with self._changed:
            self._waiting += 1
            try:
                return self._changed.wait_for(predicate, timeout)
            finally:
                self._waiting -= 1

    @property
    def junk_only(self) -> bool:
        """True while the reader keeps to ``junk_duty`` (its recent reads were all junk)."""
        return self.junk_streak >= self.junk_reads

    @property
    def duty(self) -> float:
        """The share of a core the reader may spend now: ``junk_duty`` while ``junk_only``."""
        return self.junk_duty if self.junk_only else self.max_duty

    def _judge(self, delivered: int, rejected: int) -> None:
        """Update the junk streak after a read that delivered ``delivered`` events and grew
        ``bad`` by ``rejected`` (a read with neither, a quiet timeout, leaves it as it is)."""
        if delivered:
            was_junk_only, self.junk_streak = self.junk_only, 0
            if was_junk_only:
                log.info("input %s: good events again; reading at full budget", self.name)
                self._notify()
        elif rejected:
            self.junk_streak += 1
            if self.junk_streak == self.junk_reads:
                self.junk_spells += 1
                log.info("input %s: %d reads of junk only; reading at %g%% of a core until an event "
                         "comes", self.name, self.junk_reads, self.junk_duty * 100)
                self._notify()

    def _spend(self, budget: tuple[float, float], spent: float) -> tuple[float, float]:
        """The (tokens, time) of the CPU budget after a read that took ``spent`` seconds of CPU;
        pauses first when the tokens ran out."""
        tokens, last = budget
        now, duty = time.monotonic(), self.duty
        tokens = min(self.burst, tokens + (now - last) * duty) - spent
        if tokens < 0.0:
            pause = -tokens / duty
            self.paused += pause
            self._stop.wait(pause)
            now, tokens = time.monotonic(), 0.0
        return tokens, now

    def _run(self) -> None:
        opened = False
        budget = (self.burst, time.monotonic())
        while not self._stop.is_set():
            if not opened:
                try:
                    self._open()
                    opened = True
                    self._set_status("connected")
                except DeviceUnavailable as exc:
                    self._set_status("lost" if self.status in ("connected", "lost") else "connecting", str(exc))
                    self._stop.wait(self.reconnect_interval)
                    continue
                except Exception as exc:  # opening crashed: report it, retry as for an unplug
                    log.exception("input %s: open failed", self.name)
                    self.bad["reader_error"] += 1
                    self._safe_close()
                    self._set_status("lost", f"open failed: {type(exc).__name__}: {exc}".rstrip(": "))
                    self._stop.wait(self.reconnect_interval)
                    continue
            try:
                cpu, count, bad = time.thread_time(), self.events, self.bad.total()
                self.emit_all(self._read(self.read_timeout))
                self._judge(self.events - count, self.bad.total() - bad)
                if self._waiting:       # one attribute read per read when nobody waits
                    self._notify()
                budget = self._spend(budget, time.thread_time() - cpu)
            except DeviceLost as exc:
                opened = self._lose(str(exc))
            except Exception as exc:  # a parser bug or a device we did not foresee: never die silently
                log.exception("input %s: reader failed", self.name)
                self.bad["reader_error"] += 1
                opened = self._lose(f"reader failed: {type(exc).__name__}: {exc}".rstrip(": "))
        if opened:
            self._safe_close()

    def _lose(self, reason: str) -> bool:
        """Close after a loss or a reader failure, say why, wait, and retry (as for an unplug)."""
        self._safe_close()
        self._set_status("lost", reason)
        self._stop.wait(self.reconnect_interval)
        return False

    def _safe_close(self) -> None:
        try:
            self._close()
        except Exception:  # a device failing while closing must not kill the thread
            log.exception("input %s: error while closing", self.name)
