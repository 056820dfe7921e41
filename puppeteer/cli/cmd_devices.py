"""``puppeteer devices``: the controllers this machine sees and the profile each one matches.

A missing subsystem is one line (e.g. no ALSA sequencer), never a traceback, and the other
kinds are still listed; the exit status is 0 because a machine without MIDI is not a mistake.
"""

from __future__ import annotations

import argparse

from puppeteer.inputs import discover, profiles


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--profiles", action="store_true", help="also list the known device profiles")


def _match(found: discover.Found) -> str:
    """What ``live`` would do with a device: its profile and default mapping, as the resolver
    (``puppeteer.inputs.resolve``) says for its URL."""
    from puppeteer.errors import UserError
    from puppeteer.inputs.resolve import resolve
    hint = {"hid": "x, rz, button_1", "serial": "0, 1, 2", "osc": "/1/fader1"}.get(found.kind, "cc:1:7")
    try:
        device = resolve(found.url) if found.url else None
    except UserError:
        device = None
    if device is None or device.profile is None:
        name = f"profile {found.profile}" if found.profile else "no profile"
        return f"{name} (use addresses such as {hint})"
    mapping = f"mapping {device.mapping.name}" if device.mapping else "no default mapping"
    return f"profile {device.profile.name}, {mapping}"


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
            print(f"{kind.upper()}: {f.name}  [{f.direction}]  {_match(f)}  -> {f.url}")
    if args.profiles:
        for p in profiles.profiles().values():
            print(f"profile {p.name}: {p.title} ({p.kind}, ports {', '.join(p.ports)}, "
                  f"{len(p.controls)} controls)")
    return 0
