"""The record key's side of recording: start/stop a take recorder plugged into the live loop.

The take recorder itself lives with the takes code (``puppeteer.takes.live.LiveRecorder``);
this module is the seam. A recorder is a FrameHook with ``start() -> str`` and ``stop() -> str``
(each returns the line the overlay shows, e.g. the take's path) and a ``recording`` flag; it sees
every frame through ``on_frame`` (``Frame.events`` are the raw events, ``Frame.state`` the face
state, copy what you keep). ``RecordControl`` is given a factory ``() -> Recorder`` by the live
app (which makes it from the parts a recorder uses); with none, the record key says "recording
unavailable" on screen instead of failing. The recorder is made at the first start.

A recorder that raises (disk full, no permission) is reported in one line and the show goes on.
"""

from __future__ import annotations

import logging
from typing import Callable, Protocol

log = logging.getLogger(__name__)


class Recorder(Protocol):
    recording: bool

    def start(self) -> str: ...

    def stop(self) -> str: ...

    def on_frame(self, frame) -> None: ...

    def close(self) -> None: ...


class RecordControl:
    """A FrameHook wrapping the recorder: ``toggle()`` from the record key or a controller."""

    def __init__(self, factory: Callable[[], Recorder] | None, messages) -> None:
        self.messages = messages
        self._factory = factory
        self.recorder: Recorder | None = None

    @property
    def available(self) -> bool:
        return self._factory is not None

    @property
    def recording(self) -> bool:
        return bool(self.recorder is not None and self.recorder.recording)

    def _ensure(self):
        if self.recorder is None and self._factory is not None:
            self.recorder = self._factory()
        return self.recorder

    def start(self) -> bool:
        recorder = self._ensure()
        if recorder is None:
            self.messages.say("recording unavailable (no take recorder is installed)", "warning", key="record")
            return False
        if recorder.recording:
            return True
        try:
            line = recorder.start()
        except Exception as exc:   # disk full, permissions: say so, keep performing
            log.exception("recorder failed to start")
            self.messages.say(f"recording failed: {exc}", "error", key="record")
            return False
        self.messages.say(f"recording {line}".strip(), "error", key="record", sticky=True)
        return True

    def stop(self) -> bool:
        recorder = self.recorder
        if recorder is None or not self.recording:
            return False
        try:
            line = recorder.stop()
        except Exception as exc:
            log.exception("recorder failed to stop")
            self.messages.say(f"recording failed while stopping: {exc}", "error", key="record")
            return False
        self.messages.say(f"take saved {line}".strip(), "info", key="record")
        return True

    def toggle(self) -> bool:
        """Start or stop; returns whether a take is recording afterwards."""
        if self.recording:
            self.stop()
        else:
            self.start()
        return self.recording

    def on_frame(self, frame) -> None:
        if self.recorder is not None and self.recorder.recording:
            try:
                self.recorder.on_frame(frame)
            except Exception as exc:
                log.exception("recorder failed on a frame")
                self.messages.say(f"recording stopped: {exc}", "error", key="record")
                try:
                    self.recorder.stop()
                except Exception:
                    log.exception("recorder failed to stop after an error")

    def close(self) -> None:
        if self.recording:
            self.stop()
        if self.recorder is not None:
            self.recorder.close()
