"""Does a device selector (from a URL or a mapping) pick a given device name?

One rule for every source kind, so ``midi:nanoKONTROL2`` and ``device = "nanokontrol2"`` in a
mapping pick the same ports: an empty selector or ``*`` picks everything; a profile name picks
what the profile's port patterns match; a selector with ``*?[`` is an fnmatch pattern; anything
else picks the device of exactly that name or, failing that, any device whose name contains it
(case-insensitive), because port names carry OS-dependent suffixes such as ``MIDI 1 20:0``.
"""

from __future__ import annotations

import fnmatch
from functools import lru_cache

from puppeteer.inputs import profiles


def selects(selector: str | None, device: str) -> bool:
    return _selects(selector or "", device)


@lru_cache(maxsize=4096)
def _selects(selector: str, device: str) -> bool:
    if selector in ("", "*"):
        return True
    low, dev = selector.lower(), device.lower()
    for profile in profiles.profiles().values():
        if profile.name.lower() == low:
            return profile.matches(device)
    if any(ch in selector for ch in "*?["):
        return fnmatch.fnmatchcase(dev, low)
    return dev == low or low in dev
