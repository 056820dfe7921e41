"""Auto-detection for ``puppeteer live`` without a show file: what is plugged in, what is missing.

Every input kind's lister (``puppeteer.inputs.discover.LISTERS``) is asked what it sees. A kind
that cannot work on this machine (no ALSA sequencer, no hidraw access, no serial ports) gives
one clear line; a device seen is opened with the default mapping of the profile its URL
resolves to (``puppeteer.inputs.resolve``); one nothing maps says so once. When nothing is
found the app still starts, with the control panel open so the face can be played with the
mouse, and a hint to try the demo show with simulated devices.
"""

from __future__ import annotations

from dataclasses import dataclass

from puppeteer.app.show import DeviceSpec, Show, unmapped_told
from puppeteer.errors import UserError
from puppeteer.inputs.resolve import resolve

DEMO_HINT = "try --config configs/shows/demo.toml (simulated devices)"
UNMAPPED_FIX = 'write a show file with a [[device]] url = "..." and mapping = "FILE.toml" (docs/live.md)'


@dataclass(frozen=True)
class Detection:
    devices: tuple[DeviceSpec, ...]
    missing: tuple[str, ...]      # one line per subsystem that cannot work here
    ignored: tuple[str, ...]      # devices seen without a known profile


def detect(listers: dict | None = None) -> Detection:
    from puppeteer.inputs import discover  # noqa: PLC0415 - device listing only when a show asks for detection
    listers = discover.LISTERS if listers is None else listers
    devices, missing, ignored = [], [], []
    for kind, lister in listers.items():
        try:
            found = lister()
        except discover.Unavailable as exc:
            missing.append(f"{kind}: {exc}")
            continue
        except Exception as exc:  # noqa: BLE001 - a lister crashing must not stop the show from starting
            missing.append(f"{kind}: cannot list devices ({type(exc).__name__}: {exc})")
            continue
        if not found:
            missing.append(f"{kind}: no devices found")
        for item in found:
            if item.profile and item.url:
                try:
                    device = resolve(item.url)
                except UserError as exc:   # a lister's URL no scheme reads: say so, start anyway
                    missing.append(f"{kind}: {item.name}: {exc}")
                    continue
                devices.append((DeviceSpec(item.url, device.mapping, f"{item.profile} ({item.name})"),
                                device, False))
            else:
                ignored.append(f"{kind}: {item.name} (no profile; write a show file to map it)")
    return Detection(unmapped_told(devices, False, UNMAPPED_FIX), tuple(missing), tuple(ignored))


def detected_show(detection: Detection, **window) -> Show:
    """The show to run when there is no show file: the detected devices, the panel open when
    there are none."""
    return Show(path=None, title="puppeteer live (auto-detected)", devices=detection.devices,
                panel=not detection.devices, **window)
