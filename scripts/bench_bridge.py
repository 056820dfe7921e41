"""A/B: does sending the face over VMC cost frame time, with a receiver and without one?

Runs ``puppeteer live --offscreen --stats`` on the demo show (simulated controllers sweeping
every fader) in turn, round after round, as:

  base      the starting main (/work/base by default), no output
  none      this checkout, no output
  gone      this checkout, --output vmc:127.0.0.1:PORT with nothing listening on PORT
  listened  this checkout, --output vmc:127.0.0.1:PORT2 with a python-osc server counting bundles

and prints the median over rounds of each run's median frame time and of its median "hooks"
phase (every frame hook, the VMC output among them), and the ratios to "none" pair by pair.
The frames are not paced (``--frames`` offscreen runs as fast as it can), so a frame's time
is its work.

    PYTHONPATH=. python3 scripts/bench_bridge.py [--rounds 5] [--frames 300] [--base /work/base]
"""

from __future__ import annotations

import argparse
import os
import re
import socket
import statistics
import subprocess
import sys
import threading
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FRAME = re.compile(r"frame time median ([0-9.]+) ms")
HOOKS = re.compile(r"hooks ([0-9.]+) ms")


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def counting_server():
    from pythonosc.dispatcher import Dispatcher
    from pythonosc.osc_server import ThreadingOSCUDPServer
    count = [0]
    dispatcher = Dispatcher()
    dispatcher.map("/VMC/Ext/Blend/Apply", lambda *a: count.__setitem__(0, count[0] + 1))
    server = ThreadingOSCUDPServer(("127.0.0.1", 0), dispatcher)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, count


def run(tree: Path, frames: int, size: str, extra: list[str]) -> tuple[float, float]:
    cmd = [sys.executable, "-m", "puppeteer", "live", "--config", str(tree / "configs/shows/demo.toml"),
           "--offscreen", "--frames", str(frames), "--size", size, "--stats", "--no-overlay", *extra]
    env = dict(os.environ, PYTHONPATH=str(tree))
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=tree, env=env, timeout=900)
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{out.stderr}")
    return float(FRAME.search(out.stdout).group(1)), float(HOOKS.search(out.stdout).group(1))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--base", type=Path, default=Path("/work/base"))
    args = parser.parse_args()
    server, count = counting_server()
    gone, heard = free_port(), server.server_address[1]
    variants = {"none": (ROOT, []),
                "gone": (ROOT, ["--output", f"vmc:127.0.0.1:{gone}"]),
                "listened": (ROOT, ["--output", f"vmc:127.0.0.1:{heard}"])}
    if args.base.is_dir():
        variants = {"base": (args.base, []), **variants}
    results: dict[str, list[tuple[float, float]]] = {k: [] for k in variants}
    for r in range(args.rounds):
        for name, (tree, extra) in variants.items():
            results[name].append(run(tree, args.frames, args.size, extra))
        print(f"round {r + 1}: " + ", ".join(f"{k} {v[-1][0]:.2f} ms" for k, v in results.items()), flush=True)
    server.shutdown()
    print(f"\n{args.rounds} rounds of {args.frames} frames at {args.size}; bundles received by the listener: "
          f"{count[0]} (expected {args.rounds * args.frames})")
    print(f"{'variant':10} {'frame median':>13} {'hooks median':>13} {'frame / none (median of pairs)':>32}")
    for name, values in results.items():
        ratios = [v[0] / n[0] for v, n in zip(values, results["none"])]
        print(f"{name:10} {statistics.median(v[0] for v in values):10.2f} ms {statistics.median(v[1] for v in values):10.3f} ms"
              f" {statistics.median(ratios):20.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
