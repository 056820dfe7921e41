"""Turn input reports into raw control values, using a parsed report descriptor.

``pad_controls`` picks from a descriptor the fields a performer can use (axes, hat switches,
buttons) and gives each a generic name: ``x``, ``rz``, ``slider``, ``rudder``, ``hat``,
``button_1`` ... (a second field with the same usage gets ``_2``), so an unknown pad works with no
profile at all. ``ReportDecoder`` extracts their raw integers from a report. A report that is
too short or carries an unknown report ID is counted in ``bad`` and yields nothing; decoding
never raises, whatever bytes arrive.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

from puppeteer.inputs.hid.descriptor import (AXIS_NAMES, HAT_USAGE, MAX_CONTROLS, PAGE_BUTTON, Descriptor,
                                             DescriptorError, Field)

#: the raw value of a hat switch at rest (its null state) after decoding
HAT_NEUTRAL = -1


@dataclass(frozen=True)
class PadControl:
    """One named control of a pad: an axis, a hat switch or a button.

    ``field`` is where it lives in the report. For a button that comes from an array field
    (a slot holding the number of the pressed button), ``button_usage`` is that number.
    """

    name: str
    kind: str  # "axis", "hat" or "button"
    field: Field
    button_usage: int = 0

    @property
    def low(self) -> int:
        return self.field.logical_min

    @property
    def high(self) -> int:
        return self.field.logical_max


def pad_controls(descriptor: Descriptor) -> list[PadControl]:
    """The usable controls of a descriptor in report order, with unique generic names."""
    out: list[PadControl] = []
    seen: Counter[str] = Counter()
    arrays: set[tuple[int, int]] = set()

    def add(name: str, kind: str, f: Field, usage: int = 0) -> None:
        if len(out) >= MAX_CONTROLS:
            raise DescriptorError(f"more than {MAX_CONTROLS} controls (the limit for a pad)")
        seen[name] += 1
        unique = name if seen[name] == 1 else f"{name}_{seen[name]}"
        out.append(PadControl(unique, kind, f, usage))

    for f in descriptor.fields:
        key = (f.usage_page, f.usage)
        if f.variable:
            if key in AXIS_NAMES:
                add(AXIS_NAMES[key], "axis", f)
            elif key == HAT_USAGE:
                add("hat", "hat", f)
            elif f.usage_page == PAGE_BUTTON and f.usage > 0:
                add(f"button_{f.usage}", "button", f)
        elif f.usage_page == PAGE_BUTTON and (f.report_id, f.usage) not in arrays:
            # an array of button slots: one control per button it can name
            arrays.add((f.report_id, f.usage))
            for usage in range(max(f.usage, 1), f.usage_max + 1):
                add(f"button_{usage}", "button", f, usage)
    return out


class ReportDecoder:
    """Extract raw control values from input reports.

    ``decode(report)`` returns {control name: raw int} for the report's controls (a hat at rest,
    or outside its range, reads HAT_NEUTRAL). ``bad`` counts reports that could not be used.
    """

    def __init__(self, descriptor: Descriptor, controls: list[PadControl]) -> None:
        self.descriptor = descriptor
        self.controls = controls
        self.bad: Counter[str] = Counter()
        self._by_report: dict[int, list[PadControl]] = {}
        for c in controls:
            self._by_report.setdefault(c.field.report_id, []).append(c)
        # every slot of each button array, keyed by the slot its controls point at
        self._slots: dict[Field, list[Field]] = {}
        arrays: dict[tuple, list[Field]] = {}
        for s in descriptor.fields:         # grouped once: linear in the fields
            if not s.variable:
                arrays.setdefault(_array_key(s), []).append(s)
        for c in controls:
            if c.button_usage and c.field not in self._slots:
                self._slots[c.field] = arrays.get(_array_key(c.field), [])
        self._needed = {rid: max(f.bit_offset + f.bit_size for c in cs
                                 for f in self._slots.get(c.field, [c.field]))
                        for rid, cs in self._by_report.items()}
        # per report, each control's extraction worked out once: (name, array field or None,
        # button usage, bit offset, mask, sign bit, 2**size, hat range or None)
        self._plans = {rid: [_plan(c) for c in cs] for rid, cs in self._by_report.items()}

    def decode(self, report: bytes | bytearray | list[int]) -> dict[str, int]:
        data = bytes(report) if not isinstance(report, bytes) else report
        if self.descriptor.uses_report_ids:
            if not data:
                self.bad["empty_report"] += 1
                return {}
            rid, body = data[0], data[1:]
        else:
            rid, body = 0, data
        plan = self._plans.get(rid)
        if plan is None:
            if rid not in self.descriptor.report_bytes:
                self.bad["unknown_report_id"] += 1
            return {}  # a known report with nothing for us (vendor data) is not an error
        if len(body) * 8 < self._needed[rid]:
            self.bad["short_report"] += 1
            return {}
        bits = int.from_bytes(body, "little")
        values: dict[str, int] = {}
        pressed: dict[Field, set[int]] = {}
        for name, array, usage, offset, mask, sign, full, hat in plan:
            if array is not None:
                if array not in pressed:
                    pressed[array] = _array_usages(self._slots[array], bits)
                values[name] = int(usage in pressed[array])
                continue
            value = (bits >> offset) & mask
            if sign and value & sign:
                value -= full
            if hat is not None and not hat[0] <= value <= hat[1]:
                value = HAT_NEUTRAL
            values[name] = value
        return values


def _plan(c: PadControl) -> tuple:
    """How ``decode`` extracts control ``c`` (the same arithmetic as ``_extract``)."""
    f = c.field
    if c.button_usage:
        return c.name, f, c.button_usage, 0, 0, 0, 0, None
    sign = 1 << (f.bit_size - 1) if f.signed else 0
    hat = (f.logical_min, f.logical_max) if c.kind == "hat" else None
    return c.name, None, 0, f.bit_offset, (1 << f.bit_size) - 1, sign, 1 << f.bit_size, hat


def _extract(bits: int, f: Field) -> int:
    value = (bits >> f.bit_offset) & ((1 << f.bit_size) - 1)
    if f.signed and value >> (f.bit_size - 1):
        value -= 1 << f.bit_size
    return value


def _array_key(f: Field) -> tuple[int, int, int, int]:
    """Slots with the same key are one button array."""
    return f.report_id, f.usage_page, f.usage, f.usage_max


def _array_usages(slots: list[Field], bits: int) -> set[int]:
    """Button numbers named by the slots of one button array."""
    out = set()
    for slot in slots:
        value = _extract(bits, slot)
        if slot.logical_min <= value <= slot.logical_max:
            out.add(slot.usage + value - slot.logical_min)
    return out
