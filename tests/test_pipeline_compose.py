"""One frame composer: a face state gives the same pixels through ``render``, ``export --frames``,
``play --offscreen`` and the live app's loop, and the head pose turns the head in every one."""

import numpy as np
import pytest
from PIL import Image

from puppeteer.cli.main import main
from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.mapping.space import mapping_space
from puppeteer.pipeline.compose import Poser, pose_face
from puppeteer.pipeline.headless import HeadlessFace
from tests.takes_support import write_take

SIZE = (160, 120)
LEVELS = {"head_yaw": 0.6, "head_pitch": -0.3, "gaze_x": 0.5, "jaw_open": 0.4, "zygomatic_major_left": 0.8}


def pixels(path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)


def live_frame(levels: dict) -> np.ndarray:
    """The live app's loop (offscreen, overlay and panel hidden, no blinks) showing ``levels``."""
    from puppeteer.app.live import LiveApp
    from puppeteer.app.show import Show
    from puppeteer.pipeline.clock import FixedClock
    from puppeteer.pipeline.surface import OffscreenSurface, read_image

    class Hold:
        def apply(self, time, state):
            for name, value in levels.items():
                state.set(name, value)

        def close(self):
            pass

    show = Show(path=None, title="t", size=SIZE, msaa=4, overlay=False, panel=False, auto_blink=False)
    surface = OffscreenSurface(SIZE)
    app = LiveApp(show, surface, clock=FixedClock(30))
    try:
        app.loop.sources.append(Hold())
        app.loop.step()
        return np.asarray(read_image(surface.fbo), dtype=np.int16)
    finally:
        app.close()
        surface.close()


def test_render_turns_the_head_as_the_live_loop_does(tmp_path, capsys):
    size = f"{SIZE[0]}x{SIZE[1]}"
    assert main(["render", "--out", str(tmp_path / "n.png"), "--size", size]) == 0
    assert main(["render", "--out", str(tmp_path / "y.png"), "--size", size, "--set", "head_yaw=0.8"]) == 0
    assert "head_yaw" not in capsys.readouterr().err          # no "not moved by this rig" for the head
    neutral, turned = pixels(tmp_path / "n.png"), pixels(tmp_path / "y.png")
    assert (np.abs(turned - neutral).max(axis=2) > 8).sum() > 500
    assert np.array_equal(turned, live_frame({"head_yaw": 0.8}))


def test_one_state_gives_the_same_pixels_through_every_command(tmp_path):
    size = f"{SIZE[0]}x{SIZE[1]}"
    sets = ",".join(f"{k}={v}" for k, v in LEVELS.items())
    assert main(["render", "--out", str(tmp_path / "render.png"), "--size", size, "--set", sets]) == 0
    take = write_take(tmp_path / "hold.take", {k: [v, v] for k, v in LEVELS.items()})
    assert main(["export", str(take), "--frames", str(tmp_path / "frames"), "--size", size, "--aa", "msaa4",
                 "--quiet"]) == 0
    assert main(["play", str(take), "--offscreen", "--frames", "1", "--size", size, "--samples", "4",
                 "--no-overlay", "--no-panel", "--screenshot", str(tmp_path / "play.png")]) == 0
    rendered = pixels(tmp_path / "render.png")
    exported = pixels(sorted((tmp_path / "frames").glob("*.png"))[0])
    played = pixels(tmp_path / "play.png")
    live = live_frame(LEVELS)
    neutral = live_frame({})
    assert (np.abs(rendered - neutral).max(axis=2) > 8).sum() > 500     # the state shows
    for name, image in (("export --frames", exported), ("play --offscreen", played), ("live loop", live)):
        assert np.array_equal(rendered, image), f"{name} differs from render"


def test_the_poser_solves_only_when_the_levels_change_and_keeps_the_drawn_controls():
    rig = default_rig(0)
    state = FaceState(mapping_space())
    poser = Poser(rig)
    first = poser.pose(state)
    assert poser.pose(state) is first and poser.solves == 1
    state.set("head_yaw", -0.25)                              # the head turns the view, not the rig
    turned = poser.pose(state)
    assert poser.solves == 1 and turned.head == (-0.25, 0.0) and turned is not first
    assert turned.levels is first.levels                      # same face: nothing to upload again
    state.set("gaze_x", 0.5)                                  # the gaze moves the lids: a solve
    looked = poser.pose(state)
    assert poser.solves == 2 and looked.gaze == (0.5, 0.0)
    state.set("jaw_open", 0.7)
    opened = poser.pose(state)
    assert poser.solves == 3 and opened.levels is not looked.levels
    once = pose_face(rig, state)
    assert np.array_equal(once.vertices, opened.vertices) and once.rigid.keys() == opened.rigid.keys()
    assert not np.allclose(opened.vertices, rig.mesh.vertices)


def test_a_headless_face_draws_the_same_state_the_same_way_twice_and_a_look_at_point():
    rig = default_rig(0)
    state = FaceState(mapping_space())
    state.set("head_pitch", 0.5)
    with HeadlessFace(rig, SIZE) as face:
        a = face.pixels(state).copy()
        b = face.pixels(state).copy()
        eyes = rig.mesh.landmarks["eye_right_center"]
        near = face.pixels(state, look_at=eyes + [30.0, 0.0, 20.0]).copy()
    assert np.array_equal(a, b)
    assert not np.array_equal(a, near)


def test_an_unknown_view_is_one_line():
    from puppeteer.errors import UserError
    with pytest.raises(UserError, match="three-quarter"):
        HeadlessFace(default_rig(0), SIZE, view="top")
