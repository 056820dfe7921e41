"""The HID game-pad input source: finds a pad, reads its reports off the render thread.

``HidSource`` is an InputSource (see ``puppeteer.inputs.source``). ``_open`` picks the device
that fits its ``PadSelector`` from the backend's enumeration (game pads and joysticks, plus
any device a profile names), reads and parses its report descriptor and builds a PadModel
with the matching profile. ``_read`` waits at most ``read_timeout`` for one report, then drains
whatever else is queued without blocking, so a pad streaming at 1 kHz never falls behind and a
silent one never holds the thread. A read error is a lost pad; the base class reopens it when
it is back. The PadModel survives the reconnect, so the last values hold and only real changes
are sent after it.

``intake`` counts the ``reports`` read and, of those, ``changed`` (at least one event),
``unchanged`` (the same values again), ``ignored`` (a report with nothing for us, e.g. vendor
data) and ``junk`` (a report the decoder could not use).

The backend is hidapi by default and anything with the same interface otherwise, e.g. the
hid-recorder replay backend: the code below does not know which one it talks to.
"""

from __future__ import annotations

from dataclasses import dataclass

from puppeteer.errors import UserError
from puppeteer.inputs.events import ControlEvent, EventQueue
from puppeteer.inputs.hid.backend import HidapiBackend, HidUnavailable, absent_reason, describe, is_game_controller
from puppeteer.inputs.hid.descriptor import DescriptorError, parse
from puppeteer.inputs.hid.pad import PadModel
from puppeteer.inputs.hid.profile import PadProfile, load_profiles, profile_for
from puppeteer.inputs.source import DeviceLost, DeviceUnavailable, InputSource
from puppeteer.inputs.url import Option, read_options, split_url
from puppeteer.inputs.waitable import WaitableStatus

REPORT_BUFFER = 1024   # bytes asked for per read; longer than any pad report
DRAIN_LIMIT = 256      # reports taken per _read call, so stop() is never starved
SELECTOR_OPTIONS = {"serial": Option("text", None), "index": Option("integer", 0, 0, 255)}


@dataclass(frozen=True)
class PadSelector:
    """Which pad to open: by vendor/product ID (and serial), by path, or the n-th game pad."""

    vendor_id: int | None = None
    product_id: int | None = None
    serial: str | None = None
    path: bytes | None = None
    index: int = 0

    @classmethod
    def parse(cls, text: str) -> "PadSelector":
        """``054c:09cc``, ``054c:09cc?serial=AB12``, ``*`` or empty (first pad), ``*?index=1``,
        ``path=/dev/hidraw3`` (options read by the one URL option parser)."""
        split = split_url(f"hid:{text}")
        options = read_options(split.pairs, SELECTOR_OPTIONS, f"hid:{text}")
        return cls.of(split.rest, options["serial"], options["index"])

    @classmethod
    def of(cls, spec: str, serial: str | None = None, index: int = 0) -> "PadSelector":
        """The selector of a URL's device part (``054c:09cc``, ``*``, ``path=...``) and options."""
        if spec.startswith("path="):
            return cls(path=spec[5:].encode(), index=index)
        if spec in ("", "*"):
            return cls(serial=serial, index=index)
        vid, _, pid = spec.partition(":")
        try:
            return cls(int(vid, 16), int(pid, 16) if pid else None, serial, index=index)
        except ValueError:
            raise UserError(f"bad HID pad {spec!r}; expected VID:PID in hex like 054c:09cc, "
                            f"'*' for the first game pad, or path=/dev/hidrawN") from None

    def fits(self, info: dict) -> bool:
        if self.path is not None:
            return info.get("path") == self.path
        if self.vendor_id is not None and info.get("vendor_id") != self.vendor_id:
            return False
        if self.product_id is not None and info.get("product_id") != self.product_id:
            return False
        return self.serial is None or (info.get("serial_number") or "") == self.serial

    def __str__(self) -> str:
        if self.path is not None:
            return self.path.decode(errors="replace")
        if self.vendor_id is None:
            return "any game pad"
        return f"{self.vendor_id:04x}:{self.product_id or 0:04x}"


def find_pads(backend, profiles: list[PadProfile]) -> list[dict]:
    """Enumerated devices that are game controllers or that a profile names."""
    return [info for info in backend.enumerate()
            if is_game_controller(info)
            or any(p.matches(info.get("vendor_id", 0), info.get("product_id", 0)) for p in profiles)]


class HidSource(WaitableStatus, InputSource):
    """Events from one HID pad; see the module docstring."""

    def __init__(self, queue: EventQueue, selector: PadSelector | str = "*", backend=None,
                 profiles: list[PadProfile] | None = None, name: str | None = None) -> None:
        self.selector = PadSelector.parse(selector) if isinstance(selector, str) else selector
        super().__init__(name or f"hid:{self.selector}", queue)
        self._backend = backend
        self.profiles = load_profiles() if profiles is None else profiles
        self.model: PadModel | None = None
        self.info: dict = {}
        self._device = None

    @property
    def backend(self):
        """The HID backend this source reads through (hidapi, or a replay backend)."""
        return self._backend

    def _get_backend(self):
        if self._backend is None:
            try:
                self._backend = HidapiBackend()
            except HidUnavailable as exc:
                raise DeviceUnavailable(str(exc)) from None
        return self._backend

    def _choose(self) -> dict:
        backend = self._get_backend()
        try:
            every = backend.enumerate()
        except OSError as exc:
            raise DeviceUnavailable(f"cannot list HID devices: {exc}") from None
        if self.selector.vendor_id is None and self.selector.path is None:
            candidates = [i for i in find_pads(backend, self.profiles) if self.selector.fits(i)]
        else:
            candidates = [i for i in every if self.selector.fits(i)]
        if len(candidates) <= self.selector.index:
            seen = f"{len(every)} HID device(s) seen" if every else f"no HID devices ({absent_reason()})"
            raise DeviceUnavailable(f"no HID pad matching {self.selector}: {seen}")
        return candidates[self.selector.index]

    def _open(self) -> None:
        info = self._choose()
        try:
            device = self._get_backend().open_path(info["path"])
        except OSError as exc:
            raise DeviceUnavailable(f"cannot open {describe(info)}: {exc}") from None
        try:
            descriptor = bytes(device.get_report_descriptor(4096))
            parsed = parse(descriptor)
            device.set_nonblocking(1)
        except (OSError, ValueError) as exc:  # DescriptorError is a ValueError
            device.close()
            kind = "bad report descriptor" if isinstance(exc, DescriptorError) else "error"
            raise DeviceUnavailable(f"{describe(info)}: {kind}: {exc}") from None
        if self.model is None or self.model.descriptor != parsed:
            profile = profile_for(info.get("vendor_id", 0), info.get("product_id", 0), self.profiles,
                                  fallback_name=(info.get("product_string") or "gamepad").strip())
            self.model = PadModel(profile.name, parsed, profile)
            self.bad = self.model.bad
        self.info, self._device = info, device

    def _read(self, timeout: float) -> list[ControlEvent]:
        device, model = self._device, self.model
        assert device is not None and model is not None      # _read runs only after _open
        out: list[ControlEvent] = []
        intake = self.intake
        try:
            report = device.read(REPORT_BUFFER, max(1, int(timeout * 1000)))
            count = 0
            while report:
                events = model.feed(report)
                intake["reports"] += 1
                intake[model.last_outcome] += 1
                out.extend(events)
                count += 1
                if count >= DRAIN_LIMIT:     # never read a report that would not be fed
                    break
                report = device.read(REPORT_BUFFER)
        except (OSError, ValueError) as exc:
            raise DeviceLost(f"{describe(self.info)}: {exc}") from None
        return out

    def _close(self) -> None:
        if self._device is not None:
            device, self._device = self._device, None
            device.close()
