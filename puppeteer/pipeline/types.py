"""The contract between the frame loop and what plugs into it.

A *surface* is where a frame is drawn and shown (a window, an offscreen framebuffer); a *clock*
says when each frame is (the wall clock live, exact steps in export and playback); the *engine*
turns the frame's drained control events into face controls; a *state source* writes face
controls for the moment being drawn (a take playing underneath live input, an OpenFace clip, a
MIDI file); a *frame hook* sees every finished frame (the take recorder, latency statistics, a
video writer). The loop owns the order: drain events -> engine -> sources -> solve -> draw ->
present -> hooks. Neither side imports the other's modules: both name these Protocols, which the
real parts satisfy structurally (mypy checks it where they are passed in).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Protocol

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


class Clock(Protocol):
    """When frames are: ``tick`` waits (if the clock paces) and gives the next frame's time."""

    fps: float | None

    def start(self) -> None: ...

    def tick(self) -> float:
        """Wait (if this clock paces) and return the next frame's time in seconds."""

    @property
    def now(self) -> float:
        """The current frame's moment on the ``time.monotonic`` scale."""


class Surface(Protocol):
    """Where the loop draws and shows a frame: a window or an offscreen framebuffer.

    ``ctx`` is the moderngl context, ``fbo`` the framebuffer a frame is drawn into, ``size`` its
    pixels, ``window_size`` the size cursor positions are measured in. Window input arrives as
    ``WindowInput`` records through the handler; ``poll`` delivers it.
    """

    is_window: bool
    ctx: Any
    fbo: Any
    size: tuple[int, int]
    window_size: tuple[int, int]

    @property
    def should_close(self) -> bool: ...

    @property
    def fullscreen(self) -> bool: ...

    def set_input_handler(self, handler: Callable[[Any], None]) -> None: ...

    def poll(self) -> None: ...

    def present(self) -> None: ...

    def set_fullscreen(self, on: bool, monitor: int = 0) -> None: ...

    def request_close(self) -> None: ...

    def close(self) -> None: ...


ActionCallback = Callable[[str | None, ControlEvent], None]     # (argument or None, the event that fired it)


class Engine(Protocol):
    """Turns a frame's control events into face controls (the MappingEngine)."""

    def step(self, events: list[ControlEvent], now: float | None = None) -> None:
        """Apply ``events`` (drained for this frame) and advance time-based mappings to ``now``."""

    def on_action(self, name: str, callback: ActionCallback) -> None:
        """Call ``callback(argument, event)`` when a mapping fires action ``name``."""
