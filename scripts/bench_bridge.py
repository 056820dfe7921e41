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

First, in this process, it times the VMC hook alone (``on_frame`` of one frame's face state:
ARKit weights, the bundle, the send) in interleaved blocks, sending to a listening python-osc
server and to a port nobody listens on: the cost a frame pays for the output, with far less
noise than whole frames on a shared machine.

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
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FRAME = re.compile(r"frame time median ([0-9.]+) ms")
HOOKS = re.compile(r"hooks ([0-9.]+) ms")


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _serve(port_out, count, stop) -> None:
    from pythonosc.dispatcher import Dispatcher
    from pythonosc.osc_server import BlockingOSCUDPServer

    def applied(*args) -> None:
        with count.get_lock():
            count.value += 1
    dispatcher = Dispatcher()
    dispatcher.map("/VMC/Ext/Blend/Apply", applied)
    server = BlockingOSCUDPServer(("127.0.0.1", 0), dispatcher)
    server.timeout = 0.1
    port_out.value = server.server_address[1]
    while not stop.is_set():
        server.handle_request()
    server.server_close()


class CountingServer:
    """A python-osc server in a process of its own (its parsing must not share this process's
    interpreter lock with what is being timed), counting VMC bundles."""

    def __init__(self) -> None:
        import multiprocessing as mp
        import time
        self.port, self.count, self.stop = mp.Value("i", 0), mp.Value("i", 0), mp.Event()
        self.process = mp.Process(target=_serve, args=(self.port, self.count, self.stop), daemon=True)
        self.process.start()
        while self.port.value == 0:
            time.sleep(0.01)

    def close(self) -> int:
        self.stop.set()
        self.process.join(5)
        return self.count.value


def run(tree: Path, frames: int, size: str, extra: list[str]) -> tuple[float, float]:
    cmd = [sys.executable, "-m", "puppeteer", "live", "--config", str(tree / "configs/shows/demo.toml"),
           "--offscreen", "--frames", str(frames), "--size", size, "--stats", "--no-overlay", *extra]
    env = dict(os.environ, PYTHONPATH=str(tree))
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=tree, env=env, timeout=900, check=False)
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{out.stderr}")
    return float(FRAME.search(out.stdout).group(1)), float(HOOKS.search(out.stdout).group(1))


def hook_ab(blocks: int = 15, calls: int = 400) -> None:
    import time

    from puppeteer.bridge.open import open_output
    from puppeteer.face.controls import FaceState
    from puppeteer.mapping.space import mapping_space

    class Frame:
        def __init__(self, state, t):
            self.state, self.time = state, t
    state = FaceState(mapping_space())
    state.set("expression:happiness", 0.4)        # the expression layer resolves each frame
    state.set("gaze_x", -0.3)
    server = CountingServer()
    hooks = {"listened": open_output(f"vmc:127.0.0.1:{server.port.value}", state.space),
             "gone": open_output(f"vmc:127.0.0.1:{free_port()}", state.space, say=lambda *a: None)}
    per: dict[str, list[float]] = {k: [] for k in hooks}
    t = 0.0
    for _ in range(blocks):
        for name, hook in hooks.items():
            began = time.perf_counter()
            for _ in range(calls):
                t += 1 / 60
                hook.on_frame(Frame(state, t))
            per[name].append((time.perf_counter() - began) / calls * 1e6)
    ratios = [g / h for g, h in zip(per["gone"], per["listened"])]
    print(f"VMC hook alone, {blocks} interleaved blocks of {calls} frames (median of block means):")
    for name, values in per.items():
        print(f"  {name:9} {statistics.median(values):8.1f} us per frame")
    import time
    time.sleep(0.5)
    got = server.close()
    print(f"  gone / listened (median of pairs) {statistics.median(ratios):.3f}; "
          f"bundles the listener got: {got} of {blocks * calls}; sends refused while gone: {hooks['gone'].sender.dropped}")
    for hook in hooks.values():
        hook.close()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--base", type=Path, default=Path("/work/base"))
    parser.add_argument("--hook-only", action="store_true", help="only the in-process hook timing")
    args = parser.parse_args()
    hook_ab()
    if args.hook_only:
        return 0
    server = CountingServer()
    gone, heard = free_port(), server.port.value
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
    got = server.close()
    print(f"\n{args.rounds} rounds of {args.frames} frames at {args.size}; bundles received by the listener: "
          f"{got} (expected {args.rounds * args.frames})")
    print(f"{'variant':10} {'frame median':>13} {'hooks median':>13} {'frame / none (median of pairs)':>32}")
    for name, values in results.items():
        ratios = [v[0] / n[0] for v, n in zip(values, results["none"])]
        print(f"{name:10} {statistics.median(v[0] for v in values):10.2f} ms {statistics.median(v[1] for v in values):10.3f} ms"
              f" {statistics.median(ratios):20.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
