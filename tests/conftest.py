"""Shared fixtures for the input and mapping tests: simulated MIDI, control space, fake clock."""

from __future__ import annotations

import pytest

from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import ControlEvent
from puppeteer.inputs.midi import simbackend
from puppeteer.mapping.space import mapping_space


@pytest.fixture
def sim():
    """The simulated MIDI backend, emptied before and after each test."""
    simbackend.reset()
    yield simbackend
    simbackend.reset()


@pytest.fixture
def space():
    return mapping_space()


@pytest.fixture
def state(space):
    return FaceState(space)


def cc_event(control: str, value7: int, t: float = 0.0, device: str = "dev") -> ControlEvent:
    """A 7-bit CC event as the decoder makes it."""
    return ControlEvent(device, control, value7, value7 / 127.0, t, "cc")


def note_event(control: str, velocity7: int, t: float = 0.0, device: str = "dev") -> ControlEvent:
    v = velocity7 / 127.0
    return ControlEvent(device, control, velocity7, v, t, "note", velocity=v)
