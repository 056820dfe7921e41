"""The take recorder of the live app: the record key (and a mapping's ``record`` action) makes takes.

The live app (``puppeteer.app.live``) makes its recorder from the parts it uses:
``LiveRecorder(space, rig, show, mapping, messages)`` is a TakeRecorder writing into the show's
record folder (``[record] folder``), with the rig's identity and the mapping in the header. The
writer's one-line reports (disk full, writing again) arrive on the writer thread; they are
queued and handed to the overlay's messages from the frame thread, in ``on_frame``.
"""

from __future__ import annotations

from collections import deque
from pathlib import Path

from puppeteer.errors import UserError
from puppeteer.takes import format as fmt
from puppeteer.takes.recorder import TakeRecorder
from puppeteer.takes.writer import reason


class LiveRecorder:
    """The live app's Recorder: ``start() -> str``, ``stop() -> str``, ``recording``, a FrameHook.

    Args:
        space: the face state's ControlSpace.
        rig: the FaceRig performed (its identity goes in the take's header).
        show: the show (``record_folder``, ``fps``, ``path``).
        mapping: the mapping in use (written in the header), or None.
        messages: the overlay's Messages (``say(line, level, key=...)``), or None.
        writer_options: go to the TakeWriter (``opener``, ``max_backlog``): a soak passes
            ``opener=...`` to put the take on a disk it can fill.
    """

    def __init__(self, space, rig, show, mapping=None, messages=None, **writer_options) -> None:
        self.messages = messages
        self.folder = Path(getattr(show, "record_folder", None) or "takes")
        self._lines: deque[str] = deque(maxlen=64)
        self.recorder = TakeRecorder(space, self.folder, float(getattr(show, "fps", None) or 60.0),
                                     fmt.rig_identity(rig), mapping,
                                     {"kind": "live", "show": str(getattr(show, "path", None) or "")},
                                     on_message=self._lines.append, **writer_options)

    @property
    def recording(self) -> bool:
        return self.recorder.recording

    def start(self) -> str:
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"cannot create the take folder {self.folder}: {reason(exc)}") from None
        self._lines.clear()
        if not self.recorder.start():
            raise UserError(self.recorder.message)
        self._lines.clear()          # "recording ..." is the app's own message
        return str(self.recorder.path)

    def stop(self) -> str:
        path = self.recorder.stop()
        self._lines.clear()
        message = self.recorder.message
        return str(path) if message.startswith("take saved") else f"{path} ({message})"

    def on_frame(self, frame) -> None:
        self.recorder.on_frame(frame)
        while self._lines:
            self._say(self._lines.popleft())

    def _say(self, line: str) -> None:
        if self.messages is not None:
            self.messages.say(line, "warning", key="record")

    def close(self) -> None:
        self.recorder.close()

