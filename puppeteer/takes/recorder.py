"""The take recorder: a frame hook that writes every frame's events and face state while on.

``start``/``stop``/``toggle`` (the record key, or the mapping's ``record`` action through
``bind``) open and close one take file each; between takes the hook does nothing. On a frame it
copies what it keeps (the loop reuses its state) and hands two kinds of records to the
TakeWriter: the raw events drained for the frame, then the frame's levels. A file that cannot be
created (permissions, a missing folder, a full disk) is reported in ``message`` as one line and
the show goes on without a take.
"""

from __future__ import annotations

import datetime as _dt
import logging
import time
from pathlib import Path
from typing import Callable

from puppeteer.pipeline.frame import Frame
from puppeteer.face.controls import ControlSpace
from puppeteer.takes import format as fmt
from puppeteer.takes.writer import TakeWriter, reason

log = logging.getLogger(__name__)


def take_name(now: float | None = None) -> str:
    """A file name for a new take from the wall clock: take-20261212-165501.jsonl."""
    stamp = _dt.datetime.fromtimestamp(time.time() if now is None else now).strftime("%Y%m%d-%H%M%S")
    return f"take-{stamp}.jsonl"


class TakeRecorder:
    """Frame hook recording takes.

    Args:
        space: the control space of the states it will see (its targets become the header's).
        out: a take file, or a folder in which each take gets a time-stamped name.
        fps: the nominal frame rate written in the header.
        rig_id: ``format.rig_identity(rig)`` of the rig the face is solved with.
        mapping: the Mapping in use (its files are kept in the header for remapping later).
        source: what drove the face, for the header (e.g. {"kind": "record", "inputs": [...]}).
        writer_options: passed to TakeWriter (``opener``, ``max_backlog``, ``overwrite``).
        on_message: called with every one-line status change (the overlay shows them).
        timecode: called at the start of each take for the header's timecode fields
            (``format.header``; e.g. chased from MIDI Time Code); None: from the wall clock.
    """

    def __init__(self, space: ControlSpace, out: Path | str, fps: float = 60.0, rig_id: str | None = None,
                 mapping=None, source: dict | None = None, on_message: Callable[[str], None] | None = None,
                 timecode: Callable[[], dict] | None = None, **writer_options) -> None:
        self.space = space
        self.out = Path(out)
        self.fps = fps
        self.rig_id = rig_id
        self.mapping = mapping
        self.source = source
        self.on_message = on_message
        self.timecode = timecode
        self.writer_options = writer_options
        self.writer: TakeWriter | None = None
        self.path: Path | None = None
        self.message = ""
        self.takes: list[Path] = []
        self._targets = fmt.targets_of(space)
        self._controls = len(space.controls)
        self._t0: float | None = None
        self._mono0 = 0.0
        self._frame = 0

    @property
    def recording(self) -> bool:
        return self.writer is not None

    # -- control -------------------------------------------------------------------------------
    def start(self) -> bool:
        """Open a new take; False (and ``message`` says why) when the file cannot be created."""
        if self.writer is not None:
            return True
        path = self.out / take_name() if self.out.is_dir() else self.out
        header = fmt.header(self.space, self.fps, self.rig_id, fmt.mapping_info(self.mapping), self.source,
                            timecode=self.timecode() if self.timecode is not None else None)
        try:
            self.writer = TakeWriter(path, header, on_message=self._say, **self.writer_options)
        except OSError as exc:
            self._say(f"cannot record to {path}: {reason(exc)}; the show goes on without a take")
            return False
        self.path, self._t0, self._frame = path, None, 0
        self._mono0 = time.monotonic()
        self.takes.append(path)
        self._say(f"recording {path}")
        return True

    def stop(self) -> Path | None:
        """Close the current take; returns its path (None when not recording)."""
        writer, self.writer = self.writer, None
        if writer is None:
            return None
        complete = writer.close()
        line = f"take saved: {writer.path} ({writer.frames} frames)" if complete else writer.message
        if line != self.message:
            self._say(line)
        return writer.path

    def toggle(self, *_args) -> None:
        """Start or stop (an action callback: ``engine.on_action('record', recorder.toggle)``)."""
        if self.recording:
            self.stop()
        else:
            self.start()

    def bind(self, engine) -> None:
        """Let the mapping's ``record`` action start and stop takes."""
        engine.on_action("record", self.toggle)

    # -- FrameHook -----------------------------------------------------------------------------
    def on_frame(self, frame: Frame) -> None:
        writer = self.writer
        if writer is None:
            return
        if self._t0 is None:
            self._t0 = frame.time
        i = self._frame
        self._frame += 1
        mono0, event_record = self._mono0, fmt.event_record
        records = [event_record(i, ev.timestamp - mono0, ev) for ev in frame.events]
        records.append(fmt.frame_record(i, frame.time - self._t0, self._values(frame.state)))
        writer.put_many(records)

    def _values(self, state) -> list[float]:
        if state.space is self.space or state.space.controls == self.space.controls:
            values = state.levels.tolist()
        else:
            values = [state.get(t) if t in state.space.index else c.rest
                      for t, c in zip(self._targets, self.space.controls)]
        for target in self._targets[self._controls:]:
            kind, _, name = target.partition(":")
            values.append((state.expressions if kind == "expression" else state.action_units).get(name, 0.0))
        return values

    def close(self) -> None:
        self.stop()

    def _say(self, line: str) -> None:
        self.message = line
        log.info("%s", line)
        if self.on_message is not None and line:
            self.on_message(line)
