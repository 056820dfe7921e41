"""The HID device interface the pad adapter talks to, and its real implementation on hidapi.

A backend has two methods, shaped after hidapi's so that the real one is a thin wrapper:

- ``enumerate()`` -> list of device-info dicts (``path``, ``vendor_id``, ``product_id``,
  ``serial_number``, ``product_string``, ``manufacturer_string``, ``usage_page``, ``usage``,
  ``interface_number``), exactly as ``hid.enumerate()`` returns them;
- ``open_path(path)`` -> an open device with ``get_report_descriptor(max_length)``,
  ``set_nonblocking(flag)``, ``read(max_length, timeout_ms=0)`` (a list of ints, empty when
  nothing arrived), ``get_product_string()`` and ``close()``; failures raise OSError.

``puppeteer.inputs.hid.replay.ReplayBackend`` implements the same two methods from a
hid-recorder file, so recorded and real pads go through the same adapter code.
"""

from __future__ import annotations

import glob

from puppeteer.inputs.hid.descriptor import GAME_APPLICATIONS, PAGE_GENERIC_DESKTOP


class HidUnavailable(OSError):
    """hidapi cannot be loaded on this machine."""


class HidapiBackend:
    """Real HID devices through cython-hidapi (``import hid``)."""

    name = "hidapi"

    def __init__(self) -> None:
        try:
            import hid  # noqa: PLC0415 - loaded only when a pad is wanted
        except ImportError as exc:  # package or its shared library missing
            raise HidUnavailable(f"hidapi is not available ({exc})") from None
        self._hid = hid

    def enumerate(self) -> list[dict]:
        return list(self._hid.enumerate())

    def open_path(self, path: bytes):
        device = self._hid.device()
        device.open_path(path)
        return device


def is_game_controller(info: dict) -> bool:
    """True for devices whose top-level usage is Joystick, Game Pad or Multi-axis Controller."""
    return info.get("usage_page") == PAGE_GENERIC_DESKTOP and info.get("usage") in GAME_APPLICATIONS


def absent_reason() -> str:
    """Why a machine may show no pads, for the one line the user sees."""
    if not glob.glob("/dev/hidraw*") and not glob.glob("/dev/usb/hiddev*"):
        return "this machine has no /dev/hidraw* devices"
    return "none is a game pad or joystick, and no profile names one"


def describe(info: dict) -> str:
    """``054c:09cc Wireless Controller`` for listings and messages."""
    name = (info.get("product_string") or "").strip() or "HID device"
    return f"{info.get('vendor_id', 0):04x}:{info.get('product_id', 0):04x} {name}"
