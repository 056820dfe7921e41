"""The contract between the frame loop and what plugs into it.

A *state source* writes face controls for the moment being drawn (a take playing underneath
live input, an OpenFace clip, a MIDI file); a *frame hook* sees every finished frame (the take
recorder, latency statistics, a video writer). The loop owns the order: drain events -> mappings
-> sources -> solve -> draw -> hooks. Neither side imports the other's modules.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import ControlEvent


@dataclass
class Frame:
    """One drawn frame.

    Attributes:
        index: frame number since the loop started (0, 1, 2, ...).
        time: seconds on the loop's clock (wall time live, exact steps in export/playback).
        state: the face state the frame shows (after mappings and sources); hooks must copy
            what they keep, the loop reuses it.
        events: the raw control events drained for this frame, in arrival order.
        swap_time: time.monotonic() when the frame was shown (None offscreen before readback).
        drain_time: time.monotonic() when the events were taken off the queue (None: unknown);
            an event waited ``drain_time - timestamp`` for its frame to start.
        present_time: time.monotonic() when the frame was handed to present (swap or finish).
    """

    index: int
    time: float
    state: FaceState
    events: list[ControlEvent] = field(default_factory=list)
    swap_time: float | None = None
    drain_time: float | None = None
    present_time: float | None = None


class StateSource(Protocol):
    """Something that writes face controls for a moment (a take, a clip, a MIDI file)."""

    def apply(self, time: float, state: FaceState) -> None:
        """Write this source's controls for ``time`` (seconds) into ``state``."""

    def close(self) -> None:
        ...


class FrameHook(Protocol):
    """Something that sees every finished frame (recorder, statistics, video writer)."""

    def on_frame(self, frame: Frame) -> None:
        ...

    def close(self) -> None:
        ...
