"""What HID game controllers this machine has, for ``puppeteer devices``.

Lists game pads and joysticks (and any HID device a profile names) with the profile each one
matches and the URL that opens it. A machine without hidapi or without /dev/hidraw* gives one
line saying so.
"""

from __future__ import annotations

from puppeteer.inputs.discover import Found, Unavailable
from puppeteer.inputs.hid.adapter import find_pads
from puppeteer.inputs.hid.backend import HidapiBackend, HidUnavailable, absent_reason, describe
from puppeteer.inputs.hid.profile import load_profiles, profile_for


def list_hid(backend=None) -> list[Found]:
    try:
        backend = backend or HidapiBackend()
        profiles = load_profiles()
        pads = find_pads(backend, profiles)
    except (HidUnavailable, OSError) as exc:
        raise Unavailable(f"HID: {exc}") from None
    if not pads:
        raise Unavailable(f"HID: no game pads ({absent_reason()})")
    out = []
    for info in pads:
        vid, pid = info.get("vendor_id", 0), info.get("product_id", 0)
        profile = profile_for(vid, pid, profiles)
        serial = info.get("serial_number") or ""
        url = f"hid:{vid:04x}:{pid:04x}" + (f"?serial={serial}" if serial else "")
        out.append(Found("hid", describe(info), "in", profile.name if profile.path else None, url))
    return out
