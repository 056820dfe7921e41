"""Every input unit of a soak accounted for, per device, from the counters along its path.

The path of a unit has three stages and each keeps its own counts, so a unit that disappears
between two of them shows up as a difference:

- the *wire*: what the simulated device put on it (MIDI messages, serial bytes, HID reports) and
  what it could not (cable out, line full, bytes still in the cable when it was pulled);
- the *adapter* (``InputSource.intake``): what it read off the wire and what each unit became
  (decoded, unchanged values, junk, dropped for a reason);
- the *app*: the ControlEvents the adapter emitted (``InputSource.emitted``), which the mapping
  engine applied (a binding took them), found no binding for, or the queue dropped when full,
  plus those still queued when the show ended.

``Ledger.checks`` lists the identities that must hold (``name``, left, right); the soak fails if
any does not.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field


@dataclass
class Ledger:
    label: str
    kind: str                              # midi, serial, hid
    unit: str                              # messages, frames, reports
    sent: int = 0                          # units the device made (on the wire or lost before it)
    wire_lost: Counter = field(default_factory=Counter)     # units that never reached the adapter
    received: int = 0                      # units the adapter read
    outcomes: Counter = field(default_factory=Counter)      # what the received units became
    junk: Counter = field(default_factory=Counter)          # the adapter's junk counters
    emitted: int = 0
    applied: int = 0
    dropped: Counter = field(default_factory=Counter)       # events: reason -> count
    checks: list[tuple[str, int, int]] = field(default_factory=list)

    @property
    def balanced(self) -> bool:
        return all(left == right for _, left, right in self.checks)

    def failures(self) -> list[str]:
        return [f"{self.label}: {name}: {left} != {right}" for name, left, right in self.checks if left != right]

    def as_dict(self) -> dict:
        return {"label": self.label, "kind": self.kind, "unit": self.unit, "sent": self.sent,
                "wire_lost": dict(self.wire_lost), "received": self.received, "outcomes": dict(self.outcomes),
                "junk": dict(self.junk), "emitted": self.emitted, "applied": self.applied,
                "dropped": dict(self.dropped), "checks": [list(c) for c in self.checks], "balanced": self.balanced}


def _events(ledger: Ledger, source, queue, engine) -> None:
    """The app stage, common to all kinds: emitted = applied + dropped[reason] + still queued."""
    devices = set(source.emitted)
    ledger.emitted = sum(source.emitted.values())
    ledger.applied = sum(engine.by_device[d]["matched"] for d in devices)
    ledger.dropped["no binding"] = sum(engine.by_device[d]["unmatched"] for d in devices)
    ledger.dropped["queue full"] = sum(queue.dropped_by_device[d] for d in devices)
    ledger.dropped["queued at exit"] = sum(1 for ev in queue.peek() if ev.device in devices)
    ledger.checks.append(("events emitted = applied + dropped", ledger.emitted,
                          ledger.applied + sum(ledger.dropped.values())))
    ledger.checks.append(("events emitted = events counted by the source", ledger.emitted, source.events))


def midi_ledger(label: str, source, queue, engine) -> Ledger:
    """A ``sim:`` MIDI controller: the SimDevice's wire counts and the MidiSource's intake."""
    device = source.device
    ledger = Ledger(label, "midi", "messages")
    ledger.sent = device.sent["sent"]
    ledger.wire_lost = Counter({"cable out": device.sent["unplugged"],
                                "no port open yet": device.sent["no_listener"]})
    intake = source.intake
    ledger.received = intake["received"]
    ledger.outcomes = Counter({k: intake[k] for k in ("decoded", "undecodable", "overrun", "port_closed",
                                                       "left_at_close") if intake[k]})
    ledger.outcomes.update({f"ignored {k}": v for k, v in source.ignored.items()})
    ledger.junk = Counter(device.bad) + Counter(source.bad)
    ledger.checks.append(("messages sent = delivered + lost on the wire", ledger.sent,
                          device.sent["delivered"] + sum(ledger.wire_lost.values())))
    ledger.checks.append(("messages delivered = received by the adapter", device.sent["delivered"], ledger.received))
    ledger.checks.append(("messages received = decoded + dropped[reason]", ledger.received,
                          sum(intake[k] for k in ("decoded", "undecodable", "overrun", "port_closed",
                                                  "left_at_close"))))
    _events(ledger, source, queue, engine)
    return ledger


PTY_BUFFER = 4096      # bytes a pty holds for its reader (N_TTY_BUF_SIZE)


def serial_ledger(label: str, source, queue, engine) -> Ledger:
    """A ``sim:sliders`` box: the simulator's line counts and the SerialSource's intake.

    A pulled cable loses what is in it, and pyserial flushes what arrived before it opened the
    port again: neither end can count those bytes, so the frames they carried are the
    difference between the frames sent and received, checked against what a pty can hold per
    unplug (and the bytes against the same bound).
    """
    sim = source.simulator
    intake = source.intake
    ledger = Ledger(label, "serial", "frames")
    on_line = sim.counts["sent"]
    ledger.sent = on_line + sim.counts["unplugged"] + sim.counts["line_full"]     # every frame made
    ledger.received = intake["frames"]
    frame_size = 3 + 2 * (source.profile.channels or 8)
    unplugs = source.losses + 1            # the last one is the end of the run
    lost = on_line - ledger.received
    lost_bytes = sim.bytes_sent - intake["bytes"]
    ledger.wire_lost = Counter({"cable out": sim.counts["unplugged"], "line full": sim.counts["line_full"],
                                "in the cable at an unplug or flushed at the reopen": lost})
    ledger.outcomes = Counter({k: intake[k] for k in ("changed", "unchanged")})
    ledger.junk = Counter(source.bad)
    bound = unplugs * (PTY_BUFFER + frame_size)
    ledger.checks.append(("bytes written = whole frames + cut frames + raw bytes", sim.bytes_sent,
                          on_line * frame_size + sim.bytes_partial + sim.bytes_raw))
    ledger.checks.append(("bytes not read fit in the unplugs' buffers", min(max(lost_bytes, 0), bound), lost_bytes))
    ledger.checks.append(("frames not read fit in the bytes not read", min(lost, -(-lost_bytes // frame_size) + unplugs),
                          lost))
    ledger.checks.append(("frames made = read + lost on the wire", ledger.sent,
                          ledger.received + sum(ledger.wire_lost.values())))
    ledger.checks.append(("frames read = changed + unchanged", ledger.received, intake["changed"] + intake["unchanged"]))
    _events(ledger, source, queue, engine)
    return ledger


def hid_ledger(label: str, source, queue, engine) -> Ledger:
    """A replayed HID pad: reports handed out by the backend and the HidSource's intake."""
    intake = source.intake
    ledger = Ledger(label, "hid", "reports")
    ledger.sent = source.backend.delivered
    ledger.received = intake["reports"]
    ledger.outcomes = Counter({k: intake[k] for k in ("changed", "unchanged", "ignored", "junk") if intake[k]})
    ledger.junk = Counter(source.bad)
    ledger.checks.append(("reports handed out = read by the adapter", ledger.sent, ledger.received))
    ledger.checks.append(("reports read = changed + unchanged + ignored + junk", ledger.received,
                          sum(intake[k] for k in ("changed", "unchanged", "ignored", "junk"))))
    _events(ledger, source, queue, engine)
    return ledger
