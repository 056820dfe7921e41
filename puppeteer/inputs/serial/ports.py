"""Find serial ports with ``serial.tools.list_ports``: by USB vendor/product ID and serial number.

Device paths change between plugs (/dev/ttyACM0 today, ttyACM1 tomorrow); USB IDs and serial
numbers do not. A port given as a path or a pyserial URL is used as it is.
"""

from __future__ import annotations

from dataclasses import dataclass

from serial.tools import list_ports

from puppeteer.inputs.serial.profile import SerialProfile


@dataclass(frozen=True)
class PortInfo:
    device: str
    vid: int | None
    pid: int | None
    serial_number: str | None
    description: str

    @property
    def usb_id(self) -> str:
        return f"{self.vid:04x}:{self.pid:04x}" if self.vid is not None and self.pid is not None else "-"


def list_serial() -> list[PortInfo]:
    """Every serial port the OS lists (USB ones carry vid/pid)."""
    try:
        ports = list_ports.comports()
    except OSError:
        return []
    return [PortInfo(p.device, p.vid, p.pid, p.serial_number, p.description or "") for p in ports]


def find_port(ids: tuple[tuple[int, int], ...], serial_number: str | None = None,
              ports: list[PortInfo] | None = None) -> PortInfo | None:
    """The first port whose (vid, pid) is in ``ids`` and whose serial number fits, if given."""
    for p in list_serial() if ports is None else ports:
        if (p.vid, p.pid) in ids and (serial_number is None or p.serial_number == serial_number):
            return p
    return None


def profile_of(port: PortInfo, profiles: list[SerialProfile]) -> SerialProfile | None:
    for profile in profiles:
        if (port.vid, port.pid) in profile.ids:
            return profile
    return None


def list_serial_found() -> list:
    """Serial ports as ``discover.Found`` rows for ``puppeteer devices``."""
    from puppeteer.inputs.discover import Found  # noqa: PLC0415 - discover imports nothing of ours
    from puppeteer.inputs.serial.profile import load_profiles  # noqa: PLC0415

    profiles = load_profiles()
    out = []
    for port in list_serial():
        profile = profile_of(port, profiles)
        name = f"{port.device} {port.usb_id} {port.description}".strip()
        url = f"serial:{port.device}" + (f"?profile={profile.name}" if profile else "")
        out.append(Found("serial", name, "in", profile.name if profile else None, url))
    return out
