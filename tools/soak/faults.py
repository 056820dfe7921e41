"""The faults a soak injects into a running show, each with what must follow it.

A fault is injected from the soak's own thread (never the render thread), held for a while and
then undone; afterwards the soak checks three things for it:

- the face is still drawn: frames kept coming through the fault (the frame-time target covers
  every frame, these included);
- the overlay said what happened: each of the fault's ``expect`` patterns matches a message the
  overlay showed between the injection and the recovery;
- control returns: ``recovered(ctx)`` becomes true within ``RECOVERY`` seconds of the undo
  (for a device: connected again and events from it applied by the mapping after the undo).

``schedule(duration, warmup, tail)`` spreads a cycle of faults (each device unplugged three
times, a serial garbage burst, a SysEx flood, HID read errors, a broken mapping, a full disk)
over the run, repeating the cycle as often as the run is long enough for.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

RECOVERY = 10.0           # seconds control has to come back after a fault is undone


@dataclass
class Fault:
    name: str
    device: str            # the device label it concerns ("" for none)
    hold: float            # seconds between injecting and undoing it

    def inject(self, ctx) -> None:
        raise NotImplementedError

    def restore(self, ctx) -> None:
        pass

    def expect(self, ctx) -> list[str]:
        """Regular expressions the overlay's messages must match (each one at least once)."""
        return []

    def recovered(self, ctx) -> bool:
        """Control is back (checked after ``restore``; the baseline is taken at the restore)."""
        return ctx.applied_since_restore(self.device) > 0 and ctx.source(self.device).status == "connected"


@dataclass
class Unplug(Fault):
    def inject(self, ctx) -> None:
        source = ctx.source(self.device)
        {"midi": lambda: source.device.unplug(), "serial": lambda: source.simulator.unplug(),
         "hid": lambda: source.backend.unplug()}[ctx.kind(self.device)]()

    def restore(self, ctx) -> None:
        source = ctx.source(self.device)
        {"midi": lambda: source.device.plug(), "serial": lambda: source.simulator.replug(),
         "hid": lambda: source.backend.replug()}[ctx.kind(self.device)]()

    def expect(self, ctx) -> list[str]:
        return [rf"^{self.device} lost\b.*reconnecting", rf"^{self.device} reconnected"]


@dataclass
class SerialGarbage(Fault):
    bytes: int = 4096
    seed: int = 1

    def inject(self, ctx) -> None:
        rng = random.Random(self.seed)
        sim = ctx.source(self.device).simulator
        for _ in range(self.bytes // 512):     # a burst of line noise, in a few writes
            sim.write(bytes(rng.randrange(256) for _ in range(512)))

    def expect(self, ctx) -> list[str]:
        return [rf"^{self.device}: \d+ bad input ignored"]

    def recovered(self, ctx) -> bool:
        return ctx.applied_since_restore(self.device) > 0


@dataclass
class SysexFlood(Fault):
    """SysEx dumps as fast as USB-MIDI carries them (about 50 KB/s), plus a few longer than the
    adapter keeps (dropped whole, counted as ``sysex_overflow``); the faders keep moving."""

    messages: int = 300
    size: int = 256
    oversize: int = 3

    def inject(self, ctx) -> None:
        device = ctx.source(self.device).device
        body = bytes(i % 128 for i in range(self.size))
        long_body = bytes(i % 128 for i in range(device.stream.max_sysex + 100))
        gap = self.hold / max(1, self.messages)
        for i in range(self.messages):
            if ctx.stopping.wait(gap):
                return
            device.send_bytes(b"\xf0" + body + b"\xf7")       # each message whole, in one write
            if i % max(1, self.messages // max(1, self.oversize)) == 0:
                device.send_bytes(b"\xf0" + long_body + b"\xf7")
        self.hold = 0.0       # the flood took its time already

    def expect(self, ctx) -> list[str]:
        return [rf"^{self.device}: .*SysEx messages ignored"]

    def recovered(self, ctx) -> bool:
        return ctx.applied_since_restore(self.device) > 0


@dataclass
class HidReadErrors(Fault):
    def inject(self, ctx) -> None:
        ctx.source(self.device).backend.fail_reads(self.hold)

    def expect(self, ctx) -> list[str]:
        return [rf"^{self.device} lost: .*read error", rf"^{self.device} reconnected"]


@dataclass
class BrokenMapping(Fault):
    """The device's mapping file saved half-written (a TOML syntax error), then fixed."""

    good: str = field(default="", repr=False)

    def inject(self, ctx) -> None:
        path = ctx.mapping_file(self.device)
        self.good = path.read_text(encoding="utf-8")
        cut = self.good[: len(self.good) // 2]
        path.write_text(cut + '\n[[map]]\ncontrol = "slider', encoding="utf-8")

    def restore(self, ctx) -> None:
        ctx.mapping_file(self.device).write_text(self.good, encoding="utf-8")

    def expect(self, ctx) -> list[str]:
        name = ctx.mapping_file(self.device).name.replace(".", r"\.")
        return [rf"{name}:\d+.*; keeping the previous mapping", r"^mapping reloaded"]

    def recovered(self, ctx) -> bool:
        return (ctx.mapping_replaced_since_restore() and not ctx.app.messages.has("mapping")
                and ctx.applied_since_restore(self.device) > 0)


@dataclass
class DiskFull(Fault):
    """The take's disk fills up, then space comes back; the take must lose nothing."""

    on_disk: int = -1              # bytes of the take file while the disk was full

    def inject(self, ctx) -> None:
        ctx.disk.fill()
        writer = ctx.writer()
        if writer is not None:        # wait until the writer has met the full disk
            writer.wait_until(lambda: bool(writer.message), self.hold)
            self.on_disk = ctx.take_size_now()    # loaded after the run: what the file held then

    def restore(self, ctx) -> None:
        ctx.disk.free()

    def expect(self, ctx) -> list[str]:
        return [r"^take .*: disk full; keeping the take in memory", r"^take .*: writing again, nothing lost"]

    def recovered(self, ctx) -> bool:
        writer = ctx.writer()
        return writer is not None and not writer.message and writer.backlog == 0 and self.on_disk > 0


def midi_unplug_hold() -> float:
    """How long a MIDI port stays unplugged: past two of the adapter's port scans. MIDI has no
    unplug event, the adapter finds a vanished port by rescanning, so a port back within one
    scan interval would never be seen gone (and the overlay rightly says nothing)."""
    from puppeteer.inputs.midi.source import MidiSource
    return max(1.0, 2.0 * MidiSource.rescan_interval + 0.25)


def cycle() -> list[Fault]:
    """One round of every fault: each device unplugged three times, the others once."""
    midi_hold = midi_unplug_hold()
    return [
        Unplug("unplug midi", "midi", midi_hold),
        SerialGarbage("serial garbage burst", "serial", 0.5),
        Unplug("unplug serial", "serial", 1.0),
        SysexFlood("midi sysex flood", "midi", 1.5),
        Unplug("unplug hid", "hid", 1.0),
        HidReadErrors("hid read errors", "hid", 1.2),
        BrokenMapping("broken mapping file", "serial", 1.5),
        Unplug("unplug midi", "midi", midi_hold),
        DiskFull("take disk full", "", 2.0),
        Unplug("unplug serial", "serial", 1.0),
        Unplug("unplug hid", "hid", 1.0),
        Unplug("unplug midi", "midi", midi_hold),
        Unplug("unplug serial", "serial", 1.0),
        Unplug("unplug hid", "hid", 1.0),
    ]


def fault_names() -> list[str]:
    """The names of the faults of a cycle, each once, in cycle order (``--only`` takes them)."""
    return list(dict.fromkeys(f.name for f in cycle()))


def fault_name(text: str) -> str | None:
    """The fault ``text`` names ("broken mapping file" or "broken-mapping-file"), or None."""
    wanted = " ".join(text.replace("-", " ").split()).lower()
    return next((n for n in fault_names() if n == wanted), None)


def schedule(duration: float, warmup: float, tail: float, spacing: float = 8.0,
             only: tuple[str, ...] = ()) -> list[tuple[float, Fault]]:
    """(start time in seconds from the run's start, fault): as many whole cycles as fit; with
    ``only``, a cycle holds just the faults of those names (to repeat one fault many times)."""
    available = max(0.0, duration - warmup - tail)

    def one_cycle() -> list[Fault]:
        return [f for f in cycle() if not only or f.name in only]

    per_cycle = len(one_cycle())
    rounds = max(1, int(available // (per_cycle * spacing)))
    faults = [f for _ in range(rounds) for f in one_cycle()]
    step = available / len(faults)
    return [(warmup + i * step, f) for i, f in enumerate(faults)]

