"""Parse a HID report descriptor into the input fields a game pad sends.

Why our own parser: the maintained Python HID parsers on PyPI (hid-tools' ``hidtools``, GPL-2.0)
are not MIT-compatible, and a game pad needs only the input side of the format. This module
follows the HID 1.11 specification (section 6.2.2): short items with a one-byte prefix (size,
type, tag), global state (usage page, logical minimum/maximum, report size/count/ID) kept on a
push/pop stack, local state (usages, usage ranges) cleared after every main item, and long
items skipped. Logical maximum is read unsigned unless the logical minimum is negative, as the
Linux kernel does, because many pads write ``25 FF`` meaning 255.

The result is a ``Descriptor``: a list of ``Field`` (one per reported value, with its report
ID, bit offset and size) that ``puppeteer.inputs.hid.decode`` turns into values. Malformed
input raises DescriptorError and nothing else; sizes are bounded so that a hostile descriptor
cannot make the parser allocate without limit.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

MAX_REPORT_BITS = 8 * 4096    # a report longer than 4 KiB is not a game pad
MAX_USAGE_RANGE = 4096        # usages one array or one Usage Minimum/Maximum pair can name
MAX_FIELDS = 8192
MAX_CONTROLS = 4096           # named controls of a pad (a real one has a few dozen)

PAGE_GENERIC_DESKTOP = 0x01
PAGE_SIMULATION = 0x02
PAGE_BUTTON = 0x09

#: application usages (Generic Desktop) that mark a game controller
GAME_APPLICATIONS = {0x04: "joystick", 0x05: "gamepad", 0x08: "multi-axis"}

#: generic names of the controls we understand, by (usage page, usage)
AXIS_NAMES: dict[tuple[int, int], str] = {
    (PAGE_GENERIC_DESKTOP, 0x30): "x", (PAGE_GENERIC_DESKTOP, 0x31): "y",
    (PAGE_GENERIC_DESKTOP, 0x32): "z", (PAGE_GENERIC_DESKTOP, 0x33): "rx",
    (PAGE_GENERIC_DESKTOP, 0x34): "ry", (PAGE_GENERIC_DESKTOP, 0x35): "rz",
    (PAGE_GENERIC_DESKTOP, 0x36): "slider", (PAGE_GENERIC_DESKTOP, 0x37): "dial",
    (PAGE_GENERIC_DESKTOP, 0x38): "wheel",
    (PAGE_SIMULATION, 0xBA): "rudder", (PAGE_SIMULATION, 0xBB): "throttle",
    (PAGE_SIMULATION, 0xC4): "accelerator", (PAGE_SIMULATION, 0xC5): "brake",
    (PAGE_SIMULATION, 0xC8): "steering",
}
HAT_USAGE = (PAGE_GENERIC_DESKTOP, 0x39)


class DescriptorError(ValueError):
    """The bytes are not a well-formed report descriptor."""


@dataclass(frozen=True)
class Field:
    """One value in an input report.

    Attributes:
        report_id: the report's ID byte (0 when the descriptor uses no IDs).
        bit_offset: where the value starts, counted from the first bit after the ID byte.
        bit_size: its width in bits.
        usage_page, usage: what it is (for array fields, the first usage of the range).
        logical_min, logical_max: the range the device promises; the value is signed when
            ``logical_min`` is negative.
        constant, variable, relative, null_state: the Input item's flags.
        usage_max: for array fields, the last usage the slot can name.
        application: the usage of the top-level collection the field belongs to.
    """

    report_id: int
    bit_offset: int
    bit_size: int
    usage_page: int
    usage: int
    logical_min: int
    logical_max: int
    constant: bool = False
    variable: bool = True
    relative: bool = False
    null_state: bool = False
    usage_max: int = 0
    application: int = 0

    @property
    def signed(self) -> bool:
        return self.logical_min < 0


@dataclass
class Descriptor:
    """Every input field of a descriptor, and the length of each input report in bytes."""

    fields: list[Field]
    report_bytes: dict[int, int]
    uses_report_ids: bool
    applications: list[int] = field(default_factory=list)

    @property
    def is_game_controller(self) -> bool:
        return any((a >> 16) == PAGE_GENERIC_DESKTOP and (a & 0xFFFF) in GAME_APPLICATIONS
                   for a in self.applications)


@dataclass
class _Globals:
    usage_page: int = 0
    logical_min: int = 0
    logical_max: int = 0
    report_size: int = 0
    report_count: int = 0
    report_id: int = 0
    lmax_raw: bytes = b""


def _unsigned(data: bytes) -> int:
    return int.from_bytes(data, "little", signed=False)


def _signed(data: bytes) -> int:
    return int.from_bytes(data, "little", signed=True) if data else 0


def items(data: bytes):
    """Yield (type, tag, payload bytes) for every short item; long items are skipped."""
    i, n = 0, len(data)
    while i < n:
        prefix = data[i]
        if prefix == 0xFE:  # long item: size byte, tag byte, payload
            if i + 2 >= n:
                raise DescriptorError(f"truncated long item at byte {i}")
            size = data[i + 1]
            if i + 3 + size > n:
                raise DescriptorError(f"truncated long item at byte {i}")
            i += 3 + size
            continue
        size = (0, 1, 2, 4)[prefix & 0x03]
        if i + 1 + size > n:
            raise DescriptorError(f"truncated item 0x{prefix:02x} at byte {i}")
        yield (prefix >> 2) & 0x03, prefix >> 4, bytes(data[i + 1:i + 1 + size])
        i += 1 + size


def parse(data: bytes) -> Descriptor:
    """Parse report-descriptor bytes; raise DescriptorError when they are malformed."""
    g = _Globals()
    stack: list[_Globals] = []
    usages: list[tuple[int, int]] = []      # (page or -1 for "current page", usage)
    usage_min: tuple[int, int] | None = None
    usage_max: tuple[int, int] | None = None
    collections: list[int] = []
    applications: list[int] = []
    fields: list[Field] = []
    bits: dict[int, int] = {}
    uses_ids = False

    def full(u: tuple[int, int]) -> tuple[int, int]:
        return (g.usage_page if u[0] < 0 else u[0], u[1])

    def local_usage(payload: bytes) -> tuple[int, int]:
        value = _unsigned(payload)
        return (value >> 16, value & 0xFFFF) if len(payload) == 4 else (-1, value)

    for kind, tag, payload in items(data):
        if kind == 0:  # main
            if tag == 0xA:  # collection
                usage = full(usages[0]) if usages else (g.usage_page, 0)
                code = (usage[0] << 16) | usage[1]
                if not collections:
                    applications.append(code)
                collections.append(code)
            elif tag == 0xC:
                if not collections:
                    raise DescriptorError("End Collection without Collection")
                collections.pop()
            elif tag == 0x8:  # input
                if g.report_id:
                    uses_ids = True
                ranged = []
                if usage_min is not None and usage_max is not None:
                    lo, hi = full(usage_min), full(usage_max)
                    if hi[1] < lo[1] or hi[1] - lo[1] > MAX_USAGE_RANGE:
                        raise DescriptorError(f"bad usage range {lo[1]}..{hi[1]} (at most {MAX_USAGE_RANGE} "
                                              "usages, rising)")
                    ranged = [(lo[0], u) for u in range(lo[1], hi[1] + 1)]
                listed = [full(u) for u in usages] + ranged
                if listed and not _unsigned(payload) & 0x02:
                    # an array names usages first..last: bound the span itself, not the list
                    # (Usage(1) Usage(0xFFFF) is two usages and 65,535 buttons)
                    span = listed[-1][1] - listed[0][1]
                    if not 0 <= span <= MAX_USAGE_RANGE:
                        raise DescriptorError(f"array usages {listed[0][1]}..{listed[-1][1]} span more "
                                              f"than {MAX_USAGE_RANGE} (the limit) or run backwards")
                fields.extend(_input_fields(g, _unsigned(payload), listed, bits,
                                            applications[-1] if applications else 0))
                if len(fields) > MAX_FIELDS:
                    raise DescriptorError(f"more than {MAX_FIELDS} input fields (the limit)")
            elif tag not in (0x9, 0xB):  # output and feature are not ours to read
                raise DescriptorError(f"unknown main item tag 0x{tag:x}")
            usages, usage_min, usage_max = [], None, None
        elif kind == 1:  # global
            _global(g, tag, payload, stack)
            if tag == 0xB:
                g = stack.pop() if stack else _fail("Pop without Push")
            elif tag == 0xA:
                stack.append(replace(g))
                if len(stack) > 64:
                    raise DescriptorError("Push stack too deep")
        elif kind == 2:  # local
            if tag == 0x0:
                if len(usages) >= MAX_USAGE_RANGE:
                    raise DescriptorError("too many usages")
                usages.append(local_usage(payload))
            elif tag == 0x1:
                usage_min = local_usage(payload)
            elif tag == 0x2:
                usage_max = local_usage(payload)
        else:
            raise DescriptorError("reserved item type")
    if collections:
        raise DescriptorError("Collection without End Collection")
    report_bytes = {rid: (n + 7) // 8 for rid, n in bits.items()}
    return Descriptor(fields, report_bytes, uses_ids, applications)


def _fail(message: str):
    raise DescriptorError(message)


def _global(g: _Globals, tag: int, payload: bytes, stack: list[_Globals]) -> None:
    if tag == 0x0:
        g.usage_page = _unsigned(payload)
    elif tag == 0x1:
        g.logical_min = _signed(payload)
        if g.lmax_raw:
            g.logical_max = _signed(g.lmax_raw) if g.logical_min < 0 else _unsigned(g.lmax_raw)
    elif tag == 0x2:
        g.lmax_raw = payload
        g.logical_max = _signed(payload) if g.logical_min < 0 else _unsigned(payload)
    elif tag == 0x7:
        g.report_size = _unsigned(payload)
        if g.report_size > 32:
            raise DescriptorError(f"report size {g.report_size} over 32 bits")
    elif tag == 0x8:
        g.report_id = _unsigned(payload)
        if not 0 < g.report_id < 256:
            raise DescriptorError(f"report ID {g.report_id} outside 1..255")
    elif tag == 0x9:
        g.report_count = _unsigned(payload)
        if g.report_count > MAX_REPORT_BITS:
            raise DescriptorError(f"report count {g.report_count} too large")


def _input_fields(g: _Globals, flags: int, usages: list[tuple[int, int]], bits: dict[int, int],
                  application: int) -> list[Field]:
    """The fields one Input item declares, advancing the report's bit counter."""
    start = bits.get(g.report_id, 0)
    total = start + g.report_size * g.report_count
    if total > MAX_REPORT_BITS:
        raise DescriptorError(f"input report {g.report_id} longer than {MAX_REPORT_BITS // 8} bytes")
    bits[g.report_id] = total
    constant, variable = bool(flags & 0x01), bool(flags & 0x02)
    if constant or g.report_size == 0 or not usages:
        return []  # padding
    common: dict[str, Any] = dict(report_id=g.report_id, bit_size=g.report_size, logical_min=g.logical_min,
                  logical_max=g.logical_max, relative=bool(flags & 0x04),
                  null_state=bool(flags & 0x40), application=application)
    out = []
    for i in range(g.report_count):
        offset = start + i * g.report_size
        if variable:
            page, usage = usages[min(i, len(usages) - 1)]
            out.append(Field(bit_offset=offset, usage_page=page, usage=usage, **common))
        else:
            page, first = usages[0]
            out.append(Field(bit_offset=offset, usage_page=page, usage=first, variable=False,
                             usage_max=usages[-1][1], **common))
    return out
