"""What device an input URL is, and which mapping it gets by default: the one place that decides.

``resolve(url)`` reads the URL with its scheme's option table and asks the scheme which device
profile (``devices/*.toml``) it names (``Scheme.identify``: by profile or port name for MIDI and
simulated MIDI controllers, by VID:PID for a HID pad, by the ``I:`` line of a hid-recorder file
for ``hidreplay:`` and ``sim:gamepad``, by the profile of a serial box, by the track's port name
for a MIDI file). The answer carries the profile and that profile's default mapping
(``configs/mappings/``), so ``live`` (with and without a show), ``record``, ``play``,
``simulate``, ``devices`` and show loading never look a profile up by the URL's text themselves.

A device that ends up without a mapping is told once, with what to do (``no_mapping_line``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from puppeteer.inputs import profiles
from puppeteer.inputs.open import parse
from puppeteer.inputs.profiles import Profile


@dataclass(frozen=True)
class Resolved:
    """An input URL and the device it names: ``profile`` None when no profile in ``devices/``
    knows it (or it is not known before the device is open, as for ``hid:*``); ``mapping`` the
    profile's default mapping file, None when it has none."""

    url: str
    scheme: str
    profile: Profile | None
    mapping: Path | None
    unknown: str = "no device profile in devices/ knows it"   # the scheme's reason for no profile
    base: str = ""                # the URL without its options

    @property
    def label(self) -> str:
        """What the overlay calls the device: the URL without its options, except where the
        options say something the performer must see (OSC's host)."""
        return self.url if self.scheme == "osc" else (self.base or self.url)

    def describe(self) -> str:
        """``'hid:054c:09cc' (Sony DualShock 4)``, or the URL alone for an unknown device."""
        return f"{self.url!r} ({self.profile.title})" if self.profile else repr(self.url)


def resolve(url: str) -> Resolved:
    """The device ``url`` names and its default mapping; UserError for a URL no scheme reads."""
    parsed = parse(url)
    name = parsed.scheme.identify(parsed.rest, parsed.options)
    profile = profiles.find(name) if name else None
    return Resolved(url, parsed.name, profile, default_mapping(profile), parsed.scheme.unknown, parsed.split.base)


def default_mapping(profile: Profile | None) -> Path | None:
    """The profile's default mapping file, if it names one that exists."""
    path = profile.mapping_path() if profile is not None else None
    return path if path is not None and path.is_file() else None


def no_mapping_line(resolved: Resolved, fix: str) -> str:
    """The one line for a device nothing maps: which device, why, and ``fix`` (what to do
    where the user is, e.g. 'add mapping = "FILE.toml" to its [[device]] or run with --mapping')."""
    if resolved.profile is None:
        why = resolved.unknown
    else:
        why = f"profile {resolved.profile.name} has no default mapping"
    return f"no mapping for {resolved.describe()} ({why}): {fix}; it will not move the face"
