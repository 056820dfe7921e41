"""Benchmark of the input pipeline: event-to-face-state latency and throughput at 1,000 events/s.

Everything runs the real path: bytes on a simulated nanoKONTROL2's wire -> ByteStream and mido's
parser -> MidiSource on its reader thread -> EventQueue -> MappingEngine (the default
nanoKONTROL2 mapping, with smoothing and soft takeover) -> FaceState.

Measured:
  1. latency, consumer waiting on the queue: from writing a message's bytes to the face state
     holding its value (what the pipeline itself costs);
  2. latency in a 60 Hz frame loop: from the adapter's event timestamp to the state write in the
     next frame (adds the wait for the frame, on average half a frame);
  3. throughput: a paced 1,000 events/s stream for a few seconds (all delivered? CPU used?) and
     a flood of messages as fast as the device side can write them (events/s the pipeline keeps
     up with).

Run: PYTHONPATH=. python3 scripts/bench_inputs.py [--seconds 3] [--rate 1000]
A benchmark, not a test: it reports numbers and asserts nothing about them.
"""

from __future__ import annotations

import argparse
import statistics
import threading
import time

from puppeteer import resources
from puppeteer.face.controls import FaceState
from puppeteer.inputs import profiles
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.midi import simbackend
from puppeteer.inputs.midi.backend import SIM
from puppeteer.inputs.midi.source import MidiSource
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.space import mapping_space

NANO = profiles.get("nanokontrol2")
FADERS = [int(NANO.address_of(f"fader{i}").split(":")[2]) for i in range(1, 9)]


def rig() -> tuple[simbackend.SimDevice, EventQueue, MidiSource, MappingEngine]:
    dev = simbackend.plug("nanoKONTROL2 (bench)")
    queue = EventQueue()
    src = MidiSource(queue, "nanokontrol2", backend_name=SIM, feedback=False).start()
    if not src.wait_until(lambda: src.status == "connected", 5.0):
        raise SystemExit(f"simulated device did not connect: {src.message}")
    engine = MappingEngine(FaceState(mapping_space()))
    engine.load(resources.config_path("mappings", NANO.mapping))
    for b in engine.bindings:  # measure the pipeline, not the takeover's dead travel
        b.takeover.mode, b.takeover.engaged = "jump", True
    engine.attach(src)
    return dev, queue, src, engine


def pct(values: list[float], p: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(p / 100 * len(ordered)))]


def ms(values: list[float]) -> str:
    return (f"median {statistics.median(values) * 1e3:.3f} ms, p99 {pct(values, 99) * 1e3:.3f} ms, "
            f"max {max(values) * 1e3:.3f} ms (n={len(values)})")


def latency_direct(n: int = 2000) -> list[float]:
    dev, queue, src, engine = rig()
    out = []
    try:
        for i in range(n):
            value = i % 128
            t0 = time.perf_counter()
            dev.send_bytes(bytes([0xB0, FADERS[3], value]))        # fader 4 -> jaw_open, no smoothing lag
            while not queue.wait(1.0):
                pass
            engine.step(queue.drain())
            out.append(time.perf_counter() - t0)
    finally:
        src.stop()
        dev.unplug()
    return out


def paced(dev: simbackend.SimDevice, rate: float, seconds: float, stop: threading.Event) -> int:
    """Send ``rate`` fader messages per second for ``seconds``; returns how many were sent."""
    sent, start, i = 0, time.monotonic(), 0
    total = int(rate * seconds)
    while sent < total and not stop.is_set():
        due = start + sent / rate
        delay = due - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        i += 1
        dev.send_bytes(bytes([0xB0, FADERS[i % 8], (i * 7) % 128]))
        sent += 1
    return sent


def frame_loop(rate: float, seconds: float) -> dict:
    dev, queue, src, engine = rig()
    stop = threading.Event()
    result = {}
    sender = threading.Thread(target=lambda: result.__setitem__("sent", paced(dev, rate, seconds, stop)))
    latencies: list[float] = []
    frame = 1.0 / 60.0
    cpu0, wall0 = time.process_time(), time.monotonic()
    sender.start()
    next_frame = time.monotonic()
    try:
        while sender.is_alive() or len(queue):
            next_frame += frame
            delay = next_frame - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            events = queue.drain()
            engine.step(events)
            now = time.monotonic()
            latencies.extend(now - e.timestamp for e in events)
    finally:
        stop.set()
        sender.join()
        src.stop()
        dev.unplug()
    wall = time.monotonic() - wall0
    result.update(latencies=latencies, cpu=(time.process_time() - cpu0) / wall, wall=wall,
                  received=src.events, dropped=queue.dropped["queue_full"], bad=sum(src.bad.values()))
    return result


def flood(n: int = 100_000) -> tuple[float, float]:
    dev, queue, src, engine = rig()
    data = bytearray([0xB0])
    for i in range(n):
        data += bytes([FADERS[i % 8], (i * 7) % 128])              # running status, as hardware does
    chunk = 300                                                       # 100 messages per write

    def write() -> None:
        for start in range(0, len(data), chunk):
            dev.send_bytes(data[start:start + chunk])
    mapped = 0
    t0 = time.perf_counter()
    writer = threading.Thread(target=write)
    writer.start()
    while mapped < n and queue.wait(2.0):
        events = queue.drain()
        engine.step(events)
        mapped += len(events)
    elapsed = time.perf_counter() - t0
    writer.join()
    src.stop()
    dev.unplug()
    return mapped / elapsed, mapped / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--rate", type=float, default=1000.0)
    args = ap.parse_args()
    print("input pipeline benchmark: simulated nanoKONTROL2 -> MidiSource -> MappingEngine -> FaceState")
    print(f"1. bytes -> face state, consumer waiting on the queue: {ms(latency_direct())}")
    r = frame_loop(args.rate, args.seconds)
    print(f"2. {args.rate:.0f} events/s for {r['wall']:.1f} s in a 60 Hz frame loop: sent {r['sent']}, "
          f"mapped {len(r['latencies'])}, dropped {r['dropped']}, bad {r['bad']}, "
          f"process CPU {r['cpu'] * 100:.1f}% of one core")
    print(f"   event timestamp -> face state (includes waiting for the frame): {ms(r['latencies'])}")
    rate, share = flood()
    print(f"3. flood of 100,000 messages: {rate:,.0f} events/s decoded and mapped ({share * 100:.1f}% delivered)")


if __name__ == "__main__":
    main()
