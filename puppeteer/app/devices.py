"""The show's input devices: opened from their URLs, watched, and swapped on a show reload.

Each ``[[device]]`` of a show becomes one InputSource (``open_source(url, queue)``) feeding the
loop's single EventQueue and attached to the mapping engine (device status, feedback). Sources
run their own reader threads and reconnect by themselves; this class only opens and closes
them, turns status changes into overlay messages ("nanokontrol2 lost: ..."), says when a device
sends junk or floods SysEx (at most once a second each), and on a reload
keeps every source whose URL is unchanged (a performer's controller is not reset because a
preset was edited), stops the removed ones and opens the new ones.
"""

from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass

from puppeteer.app.show import DeviceSpec
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.open import open_source
from puppeteer.inputs.source import InputSource

log = logging.getLogger(__name__)
NOT_JUNK = ("partial_line", "open_failed")   # counted, but expected: a line cut by opening the port


@dataclass
class Device:
    spec: DeviceSpec
    source: InputSource
    last_status: str = "connecting"
    junk_seen: int = 0          # junk (bad) and ignored SysEx counts already reported
    sysex_seen: int = 0
    next_junk_report: float = 0.0


class DeviceSet:
    def __init__(self, queue: EventQueue, engine, messages) -> None:
        self.queue = queue
        self.engine = engine
        self.messages = messages
        self.devices: list[Device] = []
        self._closing: list[threading.Thread] = []

    def open(self, specs: tuple[DeviceSpec, ...]) -> None:
        """Open every spec's source (raises UserError for a bad URL before any is started)."""
        opened = [Device(spec, open_source(spec.url, self.queue)) for spec in specs]
        for device in opened:
            self._start(device)
        self.devices.extend(opened)

    def _start(self, device: Device) -> None:
        self.engine.attach(device.source)
        device.source.start()
        self._tell_unmapped(device)

    def _tell_unmapped(self, device: Device) -> None:
        """A device nothing maps is told once (the overlay keeps it; the log has it once)."""
        key = f"unmapped:{device.spec.url}"
        if device.spec.unmapped:
            self.messages.say(device.spec.unmapped, "warning", key=key, sticky=True)
        else:
            self.messages.clear(key)

    def replace(self, specs: tuple[DeviceSpec, ...]) -> None:
        """Make the open devices those of ``specs``: keep unchanged URLs, open new, stop gone."""
        keep = {d.spec.url: d for d in self.devices}
        fresh: list[Device] = []
        new: list[Device] = []
        for spec in specs:
            if spec.url in keep:
                device = keep.pop(spec.url)
                device.spec = spec
                self._tell_unmapped(device)
                fresh.append(device)
            else:
                device = Device(spec, open_source(spec.url, self.queue))
                new.append(device)
                fresh.append(device)
        for device in keep.values():
            self._stop(device, wait=False)      # a frame never waits for a reader thread to end
        for device in new:
            self._start(device)
        self.devices = fresh

    def _stop(self, device: Device, wait: bool = True) -> None:
        def stop() -> None:
            try:
                device.source.stop()
            except Exception:  # a device failing to close must not stop the show
                log.exception("closing %s failed", device.spec.url)
        if wait:
            stop()
        else:
            thread = threading.Thread(target=stop, name=f"close:{device.spec.label}", daemon=True)
            thread.start()
            self._closing.append(thread)
        if device.source in self.engine.sources:
            self.engine.sources.remove(device.source)
        for key in ("device", "unmapped", "notice"):
            self.messages.clear(f"{key}:{device.spec.url}")

    junk_interval = 1.0          # seconds between two junk reports of one device

    def check(self, now: float | None = None) -> None:
        """Turn status changes and junk into overlay messages (call once per frame; cheap)."""
        now = time.monotonic() if now is None else now
        for device in self.devices:
            if now >= device.next_junk_report:
                self._report_junk(device, now)
            source = device.source
            status = source.status
            if status == device.last_status:
                continue
            key = f"device:{device.spec.url}"
            label = device.spec.label
            reason = f": {source.message}" if source.message else ""
            if status == "lost":
                self.messages.say(f"{label} lost{reason}; reconnecting", "error", key=key, sticky=True)
            elif status == "connected" and device.last_status == "lost":
                self.messages.say(f"{label} reconnected", "info", key=key)
            elif status == "connecting" and source.message:
                self.messages.say(f"{label} not found{reason}; still looking", "warning", key=key, sticky=True)
            elif status == "connected":
                self.messages.clear(key)
            notice = getattr(source, "notice", None)     # only some sources have one
            if status == "connected" and notice:
                # e.g. an OSC port open to the network: said with the bound address, kept on screen
                self.messages.say(f"{label}: {notice}", "warning", key=f"notice:{device.spec.url}",
                                  sticky=True)
            device.last_status = status

    def _report_junk(self, device: Device, now: float) -> None:
        """Say so when a device sends junk (garbage bytes, bad frames) or floods SysEx: the
        show goes on, but the performer should know the cable or the box is acting up."""
        source = device.source
        bad = {k: v for k, v in dict(source.bad).items() if k not in NOT_JUNK}
        junk = sum(bad.values())
        sysex = getattr(source, "ignored", {}).get("sysex", 0)
        new_junk, new_sysex = junk - device.junk_seen, sysex - device.sysex_seen
        device.junk_seen, device.sysex_seen = junk, sysex
        if new_junk <= 0 and new_sysex <= 0:
            return
        device.next_junk_report = now + self.junk_interval
        parts = []
        if new_junk > 0:
            top = ", ".join(f"{k} {v}" for k, v in sorted(bad.items(), key=lambda kv: -kv[1])[:3])
            parts.append(f"{new_junk} bad input ignored ({top} so far)")
        if new_sysex > 0:
            parts.append(f"{new_sysex} SysEx messages ignored")
        self.messages.say(f"{device.spec.label}: {'; '.join(parts)}", "warning",
                          key=f"junk:{device.spec.url}", ttl=3.0)

    def wait_connected(self, timeout: float) -> list[str]:
        """Block until every device is connected (or ``timeout`` s); labels still missing."""
        missing = []
        for device in self.devices:
            source = device.source
            if not source.wait_until(lambda s=source: s.status == "connected", timeout):
                missing.append(device.spec.label)
        return missing

    def rows(self) -> list[tuple[str, str, int, int, int]]:
        """(label, status, events, losses, bad) per device, for the overlay."""
        return [(d.spec.label, d.source.status, d.source.events, d.source.losses, sum(d.source.bad.values()))
                for d in self.devices]

    def close(self) -> None:
        for device in self.devices:
            self._stop(device)
        self.devices = []
        for thread in self._closing:
            thread.join(2.0)
        self._closing = []

