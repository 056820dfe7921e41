"""The frame loop's contract: events drained for a frame are in that frame, mappings then state
sources then solve then draw then layers then present then hooks; work repeats only when the
face changed; a failing plug-in is counted and the show goes on."""

import numpy as np
import pytest

from puppeteer.pipeline.clock import FixedClock
from puppeteer.pipeline.loop import FrameLoop
from puppeteer.app.stats import LatencyStats
from puppeteer.pipeline.surface import OffscreenSurface, read_image
from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.inputs.events import ControlEvent, EventQueue
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.loader import load_mapping

SIZE = (320, 240)


class Recorder:
    def __init__(self, log):
        self.log = log

    def apply(self, time, state):
        self.log.append(("source", time, state.get("jaw_open")))

    def on_frame(self, frame):
        self.log.append(("hook", frame.index, [e.control for e in frame.events], frame.swap_time))

    def close(self):
        self.log.append(("close",))


@pytest.fixture
def loop(gl_ctx, space, tmp_path):
    (tmp_path / "m.toml").write_text('[[map]]\ncontrol = "cc:1:4"\ntarget = "jaw_open"\n')
    state = FaceState(space)
    engine = MappingEngine(state, load_mapping(tmp_path / "m.toml", space))
    surface = OffscreenSurface(SIZE, ctx=gl_ctx)
    loop = FrameLoop(surface, default_rig(0), state, engine, EventQueue(), FixedClock(50), samples=0,
                     stats=LatencyStats())
    yield loop
    loop.close()
    surface.close()


def test_order_of_a_frame(loop):
    log = []
    rec = Recorder(log)
    loop.sources.append(rec)
    loop.hooks.append(rec)
    loop.layers.append(lambda lp, dt: log.append(("layer", lp.index, dt)))
    loop.step()
    loop.queue.put(ControlEvent("dev", "cc:1:4", 127, 1.0, 0.0))
    loop.step()
    assert log[0] == ("source", 0.0, 0.0)
    assert log[1] == ("layer", 0, 0.0)
    assert log[2][:3] == ("hook", 0, [])
    # the event queued before frame 1 is in frame 1 and the mapping wrote it before the sources ran
    assert log[3] == ("source", 0.02, 1.0)
    assert log[4] == ("layer", 1, pytest.approx(0.02))
    assert log[5][:3] == ("hook", 1, ["cc:1:4"]) and log[5][3] is not None


def test_solver_runs_only_when_a_level_changed(loop):
    for _ in range(3):
        loop.step()
    assert loop.solves == 1
    loop.state.set("mentalis", 0.5)
    loop.step()
    loop.step()
    assert loop.solves == 2


def test_a_source_moves_the_face_and_the_screenshot_is_what_was_shown(loop, tmp_path):
    loop.step()
    neutral = np.asarray(read_image(loop.surface.fbo), dtype=int)
    loop.sources.append(type("Smile", (), {"apply": lambda self, t, s: s.set("zygomatic_major_left", 1.0),
                                           "close": lambda self: None})())
    shot = tmp_path / "shot.png"
    loop.request_screenshot(shot)
    loop.step()
    smiling = np.asarray(read_image(loop.surface.fbo), dtype=int)
    from PIL import Image
    assert np.array_equal(np.asarray(Image.open(shot), dtype=int), smiling)
    diff = np.abs(smiling - neutral).max(axis=2) > 8
    assert diff.sum() > 50
    rows, cols = np.nonzero(diff)
    # the subject's left mouth corner is on the image's right half, in the lower half of the face
    assert cols.mean() > SIZE[0] / 2 and rows.mean() > SIZE[1] / 2


def test_failing_plugins_are_counted_and_reported(loop):
    reported = []
    loop.on_error = lambda where, exc: reported.append((where, str(exc)))

    class Broken:
        def apply(self, time, state):
            raise RuntimeError("boom")

        def on_frame(self, frame):
            raise RuntimeError("bang")

        def close(self):
            pass

    loop.sources.append(Broken())
    loop.hooks.append(Broken())
    for _ in range(3):
        loop.step()
    assert loop.index == 3
    assert loop.errors == {"state source Broken": 3, "frame hook Broken": 3}
    assert ("state source Broken", "boom") in reported


def test_fixed_clock_times_and_run_count(loop):
    frames = []
    loop.hooks.append(type("H", (), {"on_frame": lambda self, f: frames.append(f.time), "close": lambda self: None})())
    assert loop.run(4) == 4
    assert frames == [0.0, 0.02, 0.04, 0.06]
    assert loop.run(None, should_stop=lambda: loop.index >= 6) == 2


def test_a_resized_surface_gets_a_renderer_and_camera_of_its_size(loop, gl_ctx):
    from puppeteer.render.context import OffscreenTarget
    loop.step()
    surface = loop.surface
    surface.target.release()
    surface.target = OffscreenTarget(gl_ctx, (200, 100), samples=0)
    surface.fbo, surface.size = surface.target.resolved, (200, 100)
    loop.step()
    assert loop.frames.size == (200, 100) and loop.camera.aspect == pytest.approx(2.0)
    assert read_image(surface.fbo).size == (200, 100)


def test_an_expression_alone_moves_the_face(loop):
    loop.step()
    neutral = np.asarray(read_image(loop.surface.fbo), dtype=int)
    solves = loop.solves
    name = loop.state.space.expressions[0]
    loop.state.set(f"expression:{name}", 1.0)        # no muscle set directly: the layer resolves it
    loop.step()
    assert loop.solves == solves + 1
    moved = np.abs(np.asarray(read_image(loop.surface.fbo), dtype=int) - neutral).max(axis=2) > 8
    assert moved.sum() > 100
