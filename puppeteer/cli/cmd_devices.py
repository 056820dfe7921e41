"""``puppeteer devices``: the controllers this machine sees and the profile each one matches.

A missing subsystem is one line (e.g. no ALSA sequencer), never a traceback, and the other
kinds are still listed; the exit status is 0 because a machine without MIDI is not a mistake.
"""

from __future__ import annotations

import argparse

from puppeteer.inputs import discover, profiles


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--profiles", action="store_true", help="also list the known device profiles")


def run(args: argparse.Namespace) -> int:
    for kind, lister in discover.LISTERS.items():
        try:
            found = lister()
        except discover.Unavailable as exc:
            print(exc)
            continue
        if not found:
            print(f"{kind.upper()}: no devices")
        for f in found:
            hint = {"hid": "x, rz, button_1", "serial": "0, 1, 2", "osc": "/1/fader1"}.get(f.kind, "cc:1:7")
            match = f"profile {f.profile}" if f.profile else f"no profile (use addresses such as {hint})"
            print(f"{kind.upper()}: {f.name}  [{f.direction}]  {match}  -> {f.url}")
    if args.profiles:
        for p in profiles.profiles().values():
            print(f"profile {p.name}: {p.title} ({p.kind}, ports {', '.join(p.ports)}, "
                  f"{len(p.controls)} controls)")
    return 0
