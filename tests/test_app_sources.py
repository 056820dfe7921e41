"""State sources of the live app: eased presets and neutral, the blink envelope, cursor gaze."""

import numpy as np
import pytest

from puppeteer.app.blinker import ATTACK, HOLD, RELEASE, BlinkSource, envelope
from puppeteer.app.gaze import CursorGaze, gaze_controls
from puppeteer.app.presets import PresetPlayer
from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.face.eyes import EyeModel
from puppeteer.render.camera import Camera


def test_preset_eases_from_where_the_face_was(space):
    state = FaceState(space)
    state.set("jaw_open", 0.6)
    player = PresetPlayer({"smile": {"zygomatic_major_left": 0.8}}, ease=0.4)
    player.recall("smile")
    seen = []
    for t in np.linspace(10.0, 10.5, 11):
        player.apply(float(t), state)
        seen.append((state.get("zygomatic_major_left"), state.get("jaw_open")))
    smiles, jaws = zip(*seen)
    assert smiles[0] == 0.0 and jaws[0] == pytest.approx(0.6)          # starts where it was
    assert all(a <= b for a, b in zip(smiles, smiles[1:]))              # monotonic
    assert smiles[-1] == pytest.approx(0.8) and jaws[-1] == 0.0          # neutral + preset
    assert not player.easing
    state.set("jaw_open", 0.3)                                           # others may write after
    player.apply(11.0, state)
    assert state.get("jaw_open") == pytest.approx(0.3)


def test_neutral_and_expression_presets(space):
    state = FaceState(space)
    player = PresetPlayer(ease=0.0)
    name = space.expressions[0]
    player.recall(name)
    player.apply(0.0, state)
    assert state.get(f"expression:{name}") == 1.0
    state.set("mentalis", 0.5)
    player.neutral()
    player.apply(0.1, state)
    assert state.as_dict() == {}
    with pytest.raises(UserError, match="unknown expression"):
        player.levels_of("nosuch", space)


def test_envelope_shape():
    assert envelope(-0.1) == 0.0 and envelope(ATTACK / 2) == pytest.approx(0.5)
    assert envelope(ATTACK + HOLD / 2) == 1.0
    assert envelope(ATTACK + HOLD + RELEASE / 2) == pytest.approx(0.5)
    assert envelope(ATTACK + HOLD + RELEASE + 0.01) == 0.0


def test_blink_lays_over_and_returns_to_the_underlying_value(space):
    state = FaceState(space)
    state.set("blink", 0.2)                       # a mapping holds the lids a little closed
    blink = BlinkSource()
    blink.trigger()
    values = []
    for i in range(30):
        blink.apply(i * 0.01, state)
        values.append(state.get("blink"))
    assert max(values) == 1.0 and min(values) >= 0.2
    assert values[-1] == pytest.approx(0.2) and not blink.active and blink.count == 1
    blink.apply(0.5, state)
    state.set("blink", 0.4)                       # the mapping moves on: the blink leaves it
    blink.apply(0.6, state)
    assert state.get("blink") == pytest.approx(0.4)
    assert blink.set_auto(True) is False and not blink.automatic


class FakeBlinker:
    """The face blinker's API (level/trigger/set_auto/auto/count on the caller's clock)."""

    def __init__(self):
        self.auto, self.count, self.calls = True, 0, []
        self.start = None

    def level(self, now):
        self.calls.append(("level", now))
        if self.start is None:
            return 0.0
        return envelope(now - self.start)

    def trigger(self, now):
        self.calls.append(("trigger", now))
        self.start, self.count = now, self.count + 1
        return True

    def set_auto(self, on, now):
        self.calls.append(("auto", on, now))
        self.auto = on


class Clock:
    now = 100.0


def test_with_a_face_blinker_the_source_uses_its_levels_on_the_loop_clock(space):
    state = FaceState(space)
    clock, fake = Clock(), FakeBlinker()
    blink = BlinkSource(fake, clock)
    blink.trigger()
    assert blink.set_auto(False)
    levels = []
    for i in range(30):
        clock.now = 100.0 + i * 0.01
        blink.apply(i * 0.01, state)
        levels.append(state.get("blink"))
    assert fake.calls[0] == ("auto", False, 100.0) and fake.calls[1] == ("trigger", 100.0)
    assert max(levels) == 1.0 and levels[-1] == 0.0 and blink.count == 1
    assert not blink.automatic


@pytest.fixture
def eyes_and_camera(egg):
    eyes = EyeModel.from_mesh(egg)
    camera = Camera.preset("front", egg.vertices, aspect=640 / 360)
    return eyes, camera


def test_gaze_follows_the_cursor_direction(eyes_and_camera):
    eyes, camera = eyes_and_camera
    size = (640, 360)
    middle = (eyes.eyes["left"].centre + eyes.eyes["right"].centre) / 2
    cx, cy = camera.project(middle[None], size)[0, :2]
    centre = (cx, size[1] - cy)                   # the cursor between the eyes, window coords
    gx0, gy0 = gaze_controls(eyes, camera, centre, size)
    # the cursor over the eyes: they look back along the ray, at the viewer
    assert abs(gx0) < 0.02
    assert np.sign(gy0) == np.sign(camera.position[1] - middle[1])
    right = gaze_controls(eyes, camera, (centre[0] + 200, centre[1]), size)
    up = gaze_controls(eyes, camera, (centre[0], centre[1] - 150), size)
    assert right[0] > 0.3 and abs(right[1]) < 0.1    # screen right = the subject's left = +gaze_x
    assert up[1] > 0.3
    # across the window (the cursor is in it), further right is further to the subject's left
    xs = [gaze_controls(eyes, camera, (x, centre[1]), size)[0] for x in np.linspace(0, size[0], 24)]
    assert all(a < b for a, b in zip(xs, xs[1:])) and all(-1.0 <= x <= 1.0 for x in xs)


def test_cursor_gaze_source_writes_controls_only_when_enabled(space, eyes_and_camera):
    eyes, camera = eyes_and_camera
    state = FaceState(space)
    gaze = CursorGaze(eyes)
    gaze.camera, gaze.size = camera, (640, 360)
    gaze.move(600, 50)
    gaze.apply(0.0, state)
    assert state.get("gaze_x") == 0.0
    assert gaze.toggle()
    gaze.apply(0.0, state)
    assert state.get("gaze_x") > 0 and state.get("gaze_y") > 0
    assert CursorGaze(None, enabled=True).enabled is False
