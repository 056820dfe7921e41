"""Benchmark the HID, serial and OSC input paths (not a test: prints numbers).

    PYTHONPATH=. python3 scripts/bench_inputs_hid_serial_osc.py

Measures, on this machine: report-descriptor parsing; DualShock 4 report decoding and shaping
(PadModel.feed); the serial packetizers (framed, deej); OSC datagram parsing; and the latency
from a frame written on a pseudo-terminal to its event on the queue, through the real adapter
thread, at 1,000 frames a second.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

from pythonosc.osc_message_builder import OscMessageBuilder

from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.hid.descriptor import parse
from puppeteer.inputs.hid.pad import PadModel
from puppeteer.inputs.hid.profile import profile_for
from puppeteer.inputs.hid.replay import parse_recording
from puppeteer.inputs.osc.server import OscSource
from puppeteer.inputs.serial.adapter import SerialSource
from puppeteer.inputs.serial.framed import FramedPacketizer, encode
from puppeteer.inputs.serial.lines import DeejLines
from puppeteer.inputs.serial.profile import get
from puppeteer.inputs.serial.simulator import SliderBoxSimulator

DS4 = Path(__file__).resolve().parent.parent / "tests" / "data" / "hid" / "dualshock4.txt"


def rate(label: str, count: int, seconds: float, unit: str) -> None:
    print(f"{label:<44} {count / seconds:>12,.0f} {unit}/s   ({seconds / count * 1e6:.1f} us each)")


def bench_hid() -> None:
    rec = parse_recording(DS4.read_text())[0]
    n = 2000
    t = time.perf_counter()
    for _ in range(n):
        parse(rec.descriptor)
    rate("HID: parse the 507-byte DS4 descriptor", n, time.perf_counter() - t, "parses")
    model = PadModel("dualshock4", rec.descriptor, profile_for(rec.vendor_id, rec.product_id))
    reports = [r for _, r in rec.events]
    n = 20000
    t = time.perf_counter()
    for i in range(n):
        model.feed(reports[i % len(reports)], 0.0)
    rate("HID: decode + shape a DS4 report (feed)", n, time.perf_counter() - t, "reports")


def bench_serial() -> None:
    frame = encode([i * 100 for i in range(8)])
    data = frame * 20000
    p = FramedPacketizer(8)
    t = time.perf_counter()
    frames = p.feed(data)
    rate("serial: framed packetizer, 8 channels", len(frames), time.perf_counter() - t, "frames")
    line = b"0|128|256|384|512|640|768|1023\n"
    d = DeejLines(8)
    t = time.perf_counter()
    frames = d.feed(b"\n" + line * 20000)
    rate("serial: deej lines, 8 channels", len(frames), time.perf_counter() - t, "frames")


def bench_osc() -> None:
    b = OscMessageBuilder("/1/xy1")
    b.add_arg(0.25)
    b.add_arg(0.75)
    dgram = b.build().dgram
    src = OscSource(EventQueue())
    n = 20000
    t = time.perf_counter()
    for _ in range(n):
        src.events_from(dgram, 0.0)
    rate("OSC: parse a 2-float message to events", n, time.perf_counter() - t, "datagrams")


def bench_serial_latency() -> None:
    queue = EventQueue()
    latencies = []
    with SliderBoxSimulator(pattern=None) as box:
        src = SerialSource(queue, box.path, get("sliderbox8"))
        with src:
            src.wait_status("connected")
            for i in range(1000):
                value = (i % 1000 + 1) / 1001
                sent = time.monotonic()
                box.send([value] + [0.0] * 7)
                if queue.wait(1.0):
                    events = queue.drain()
                    latencies.append(events[-1].timestamp - sent)
                deadline = sent + 0.001   # pace at 1,000 frames/s
                while time.monotonic() < deadline:
                    pass
            bad = sum(src.bad.values())
    latencies.sort()
    print(f"{'serial: pty frame -> queued event latency':<44} median {statistics.median(latencies) * 1e3:.3f} ms,"
          f" p99 {latencies[int(len(latencies) * 0.99) - 1] * 1e3:.3f} ms over {len(latencies)} frames,"
          f" {bad} bad")


if __name__ == "__main__":
    bench_hid()
    bench_serial()
    bench_osc()
    bench_serial_latency()
