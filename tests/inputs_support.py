"""Helpers for the input and mapping tests: control events as the MIDI decoder makes them."""

from puppeteer.inputs.events import ControlEvent


def cc_event(control: str, value7: int, t: float = 0.0, device: str = "dev") -> ControlEvent:
    return ControlEvent(device, control, value7, value7 / 127.0, t, "cc")


def note_event(control: str, velocity7: int, t: float = 0.0, device: str = "dev") -> ControlEvent:
    v = velocity7 / 127.0
    return ControlEvent(device, control, velocity7, v, t, "note", velocity=v)
