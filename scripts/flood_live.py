"""Frame time of the live loop, idle and under a flood of junk on OSC and serial at once.

The real ``LiveApp`` (offscreen, EGL) reads an OSC port on 127.0.0.1 and a serial slider box on
a pseudo-terminal (framed protocol), both through their real adapters. A separate process (so
the flood's own Python never competes with the loop for this one's interpreter lock) then
sends junk for ``--seconds``: random UDP datagrams (half of them well-formed-looking OSC
headers with garbage after them) to the port and random bytes, with a sprinkle of sync bytes,
down the pty. It is bounded: ``--seconds`` of traffic, loopback only, and by default at rates a
real link could carry: 20,000 datagrams a second (about 20 Mbit/s of junk, ten times what a
control surface moving every control at 60 Hz sends) and 200,000 serial bytes a second (the
whole of a 2 Mbaud link, the fastest an Arduino's USB serial runs; the box itself is a 115,200
baud one). ``--rate max --serial-rate max`` sends as fast as the sender can instead: on a 2-core
machine the sender then takes most of a core itself (printed), which the frame loses whatever
the readers do.

Reported: the median frame time (ms) and fps idle and under the flood, their ratio, and what
each source counted as junk. The goal (issue 23): flood within 1.5x of idle. With several
``--rounds`` (idle and flood interleaved, so a neighbour's load falls on both) each round's
ratio is printed too, and their median; the machine's load average is printed before and after.
On a busy machine the wall-clock ratio says more about the neighbours than about the junk, so
two numbers that do not depend on the host's load are printed as well: the share of a core the
reader threads spent (from /proc, idle and flooded) and the frame thread's own CPU time per
frame (the work the junk would add to the frame itself, idle and flooded).

    PYTHONPATH=. python3 scripts/flood_live.py [--frames 300] [--seconds 8] [--size 640x360]

A measurement, not a test: it asserts nothing.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import textwrap
import time
import tty
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

FLOODER = textwrap.dedent("""
    import os, random, socket, sys, time
    port, fd, seconds = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
    rate, serial_rate = float(sys.argv[4]), float(sys.argv[5])     # per second; 0: as fast as it can
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rng = random.Random(7)
    junk = [rng.randbytes(rng.randrange(4, 400)) for _ in range(256)]
    junk += [b"/puppeteer/jaw\\0\\0,f\\0\\0" + rng.randbytes(rng.randrange(1, 60)) for _ in range(256)]
    chunk = 4096 if not serial_rate else max(1, min(4096, int(serial_rate / 500)))
    serial = [rng.randbytes(chunk).replace(b"\\x00", b"\\xa5") for _ in range(32)]
    os.set_blocking(fd, False)
    start = time.monotonic()
    end, sent, written, i = start + seconds, 0, 0, 0
    while (now := time.monotonic()) < end:
        # due: what the rates allow by now (everything, unbounded); bursts every 2 ms when bounded
        due = rate * (now - start) if rate else sent + 8
        serial_due = serial_rate * (now - start) if serial_rate else written + 1
        while sent < due:
            i += 1
            try:
                sock.sendto(junk[i % len(junk)], ("127.0.0.1", port))
            except OSError:
                pass
            sent += 1
        while written < serial_due:
            try:
                n = os.write(fd, serial[i % len(serial)])
            except (BlockingIOError, OSError):
                break
            written += n
            i += 1
        if rate and serial_rate:
            time.sleep(0.002)
    print(sent, written, flush=True)
""")


def frame_times(app, frames: int, cpu: list[float] | None = None) -> list[float]:
    """Wall-clock ms of ``frames`` frames (the frame thread's CPU ms appended to ``cpu``)."""
    out = []
    for _ in range(frames):
        t0, c0 = time.perf_counter(), time.thread_time()
        app.loop.step()
        out.append((time.perf_counter() - t0) * 1000.0)
        if cpu is not None:
            cpu.append((time.thread_time() - c0) * 1000.0)
    return out


def thread_seconds(native_id: int | None) -> float:
    """CPU seconds (user + system) a thread of this process has used, from /proc."""
    if native_id is None:
        return 0.0
    try:
        fields = Path(f"/proc/self/task/{native_id}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def readers_share(app, run) -> tuple[list[float], float]:
    """What ``run()`` returns, and the share of one core the reader threads used meanwhile."""
    ids = [getattr(d.source._thread, "native_id", None) for d in app.devices.devices]
    t0, c0 = time.monotonic(), sum(thread_seconds(i) for i in ids)
    out = run()
    return out, (sum(thread_seconds(i) for i in ids) - c0) / (time.monotonic() - t0)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--seconds", type=float, default=8.0, help="how long the flood lasts")
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--rounds", type=int, default=2, help="idle/flood pairs, interleaved")
    parser.add_argument("--rate", default="20000",
                        help="junk datagrams a second (default 20000), or 'max': as fast as the sender can")
    parser.add_argument("--nice", type=int, default=0,
                        help="the sender's niceness (19: it gets the cores only when the loop leaves them)")
    parser.add_argument("--serial-rate", default="200000",
                        help="junk serial bytes a second (default 200000: a 2 Mbaud link's whole capacity), "
                             "or 'max': as fast as the pty drains")
    args = parser.parse_args()

    from puppeteer.pipeline.clock import WallClock
    from puppeteer.app.live import LiveApp
    from puppeteer.app.show import DeviceSpec, Show
    from puppeteer.pipeline.surface import OffscreenSurface
    from puppeteer.render.offscreen import parse_size

    size = parse_size(args.size)
    rate = 0.0 if args.rate == "max" else float(args.rate)
    serial_rate = 0.0 if args.serial_rate == "max" else float(args.serial_rate)
    master, slave = os.openpty()
    tty.setraw(slave)
    pts = os.ttyname(slave)
    probe = __import__("socket").socket(__import__("socket").AF_INET, __import__("socket").SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()
    show = Show(path=None, title="flood", size=size, msaa=0, vsync=False, auto_blink=False,
                devices=(DeviceSpec(f"osc:{port}", None, "osc"),
                         DeviceSpec(f"serial:{pts}?protocol=framed&channels=8&baud=115200", None, "box")))
    surface = OffscreenSurface(size)
    app = LiveApp(show, surface, clock=WallClock(None))
    idle_all, flood_all, ratios = [], [], []
    idle_cpu: list[float] = []
    flood_cpu: list[float] = []
    shares: dict[str, list[float]] = {"idle": [], "flood": []}
    print("load average (1, 5, 15 min): {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))
    try:
        app.devices.wait_connected(5.0)
        frame_times(app, 60)                               # warm-up
        for _ in range(args.rounds):
            idle, share = readers_share(app, lambda: frame_times(app, args.frames, idle_cpu))
            idle_all += idle
            shares["idle"].append(share)
            c0 = os.times()
            flooder = subprocess.Popen([sys.executable, "-c", FLOODER, str(port), str(master), str(args.seconds),
                                        str(rate), str(serial_rate)],
                                       pass_fds=(master,), stdout=subprocess.PIPE, text=True,
                                       preexec_fn=(lambda: os.nice(args.nice)) if args.nice else None)
            time.sleep(0.5)                                # the flood is running
            flood, share = readers_share(app, lambda: frame_times(app, args.frames, flood_cpu))
            flood_all += flood
            shares["flood"].append(share)
            sent, written = flooder.communicate(timeout=args.seconds + 30)[0].split()
            c1 = os.times()
            sender = (c1.children_user + c1.children_system - c0.children_user - c0.children_system) / args.seconds
            ratios.append(statistics.median(flood) / statistics.median(idle))
            print(f"flood: {int(sent):,} datagrams, {int(written):,} serial bytes in {args.seconds:g} s "
                  f"(the sender took {sender * 100:.0f}% of a core); round ratio {ratios[-1]:.2f}")
        idle, flood = statistics.median(idle_all), statistics.median(flood_all)
        print(f"idle : median frame {idle:.2f} ms ({1000 / idle:.1f} fps) over {len(idle_all)} frames")
        print(f"flood: median frame {flood:.2f} ms ({1000 / flood:.1f} fps) over {len(flood_all)} frames")
        print(f"ratio flood/idle: {flood / idle:.2f} (goal: at most 1.5)")
        print(f"frame thread CPU: median {statistics.median(idle_cpu):.2f} ms idle, "
              f"{statistics.median(flood_cpu):.2f} ms flooded "
              f"(ratio {statistics.median(flood_cpu) / statistics.median(idle_cpu):.2f})")
        print(f"reader threads: {statistics.median(shares['idle']) * 100:.1f}% of a core idle, "
              f"{statistics.median(shares['flood']) * 100:.1f}% flooded")
        if len(ratios) > 1:
            print(f"median of the {len(ratios)} round ratios: {statistics.median(ratios):.2f}")
        print("load average (1, 5, 15 min): {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))
        for src in (d.source for d in app.devices.devices):
            print(f"  {src.name}: status {src.status}, junk {dict(src.bad)}, intake {dict(src.intake)}, "
                  f"paused {src.paused:.1f} s, junk-only spells {getattr(src, 'junk_spells', 0)}")
    finally:
        app.close()
        surface.close()
        os.close(master)
        os.close(slave)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
