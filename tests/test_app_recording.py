"""The record key's seam: unavailable says so, a given recorder starts, records frames and
stops, and a failing one is a message, never a crash."""

import pytest

from puppeteer.app.messages import Messages
from puppeteer.app.recording import RecordControl
from puppeteer.face.controls import FaceState
from puppeteer.pipeline.frame import Frame


class FakeRecorder:
    def __init__(self, app, fail_on=None):
        self.app, self.fail_on = app, fail_on
        self.recording = False
        self.frames = []
        self.closed = False

    def start(self):
        if self.fail_on == "start":
            raise OSError(28, "No space left on device")
        self.recording = True
        return "take-1.jsonl"

    def stop(self):
        self.recording = False
        return "take-1.jsonl"

    def on_frame(self, frame):
        if self.fail_on == "frame":
            raise OSError(28, "No space left on device")
        self.frames.append(frame.index)

    def close(self):
        self.closed = True


def frame(i, space):
    return Frame(i, i / 60, FaceState(space), [], 1.0 + i)


def test_without_a_recorder_the_overlay_says_unavailable():
    messages = Messages()
    control = RecordControl(None, messages)
    assert not control.available
    assert control.toggle() is False
    assert "recording unavailable" in messages.get("record").text


def test_a_given_recorder_records_between_start_and_stop(space):
    made = []

    def factory():
        made.append(FakeRecorder("the parts"))
        return made[-1]

    messages = Messages()
    control = RecordControl(factory, messages)
    control.on_frame(frame(0, space))
    assert not made                                       # made at the first start, not before
    assert control.toggle() is True
    assert "recording take-1.jsonl" in messages.get("record").text
    for i in (1, 2):
        control.on_frame(frame(i, space))
    assert control.toggle() is False
    control.on_frame(frame(3, space))
    assert made[0].frames == [1, 2] and len(made) == 1
    assert "take saved" in messages.get("record").text
    control.close()
    assert made[0].closed


@pytest.mark.parametrize("fail_on", ["start", "frame"])
def test_failing_recorder_is_reported_and_the_show_goes_on(space, fail_on):
    messages = Messages()
    control = RecordControl(lambda: FakeRecorder(None, fail_on), messages)
    control.start()
    control.on_frame(frame(0, space))
    assert not control.recording
    assert "No space left" in messages.get("record").text
    assert messages.get("record").level == "error"
