"""Auto-detection for ``puppeteer live`` without a show file: what is plugged in, what is missing.

Every input kind's lister (``puppeteer.inputs.discover.LISTERS``) is asked what it sees. A kind
that cannot work on this machine (no ALSA sequencer, no hidraw access, no serial ports) gives
one clear line; a device whose profile is known is opened with that profile's default mapping.
When nothing is found the app still starts, with the control panel open so the face can be
played with the mouse, and a hint to try the demo show with simulated devices.
"""

from __future__ import annotations

from dataclasses import dataclass

from puppeteer.app.show import DeviceSpec, Show, default_mapping_for

DEMO_HINT = "try --config configs/shows/demo.toml (simulated devices)"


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
                mapping = default_mapping_for(f"midi:{item.profile}") if kind == "midi" else None
                if mapping is None:
                    mapping = default_mapping_for(item.url)
                devices.append(DeviceSpec(item.url, mapping, f"{item.profile} ({item.name})"))
            else:
                ignored.append(f"{kind}: {item.name} (no profile; write a show file to map it)")
    return Detection(tuple(devices), tuple(missing), tuple(ignored))


def detected_show(detection: Detection, **window) -> Show:
    """The show to run when there is no show file: the detected devices, the panel open when
    there are none."""
    return Show(path=None, title="puppeteer live (auto-detected)", devices=detection.devices,
                panel=not detection.devices, **window)
