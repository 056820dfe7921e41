"""Resource hygiene: nothing an input source, a take or the live app opens outlives its close.

Counted, not assumed: the threads (``threading.enumerate``), the open file descriptors
(``/proc/self/fd``) and the GL objects a context made (every factory method of the context is
wrapped, and each object it returned must be released). Every case runs once before counting,
so what a library opens once per process (Mesa's EGL display, GLFW's X connection) is not
mistaken for a leak, then repeats and must come back to the same counts each time. The exits
are the three a performer uses: the frame count running out, the window closing, Ctrl-C.
"""

from __future__ import annotations

import gc
import os
import signal
import threading

import pytest

from puppeteer import resources
from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.open import open_source

ROUNDS = 3
DEVICE_URLS = {
    "midi": "sim:nanokontrol2?pattern=random&rate=200&seed=3",
    "serial": "sim:sliders?protocol=framed&pattern=hands&rate=200",
    "hid": "hidreplay:{}?speed=5&loop=1".format(resources.device_path("recordings", "dualshock4-demo.txt")),
}


def fds() -> set[str]:
    return set(os.listdir("/proc/self/fd"))


def threads() -> set[threading.Thread]:
    return {t for t in threading.enumerate() if t.is_alive()}


def counts():
    return len(threads()), len(fds())


@pytest.mark.parametrize("kind", sorted(DEVICE_URLS))
def test_opening_and_closing_a_device_leaves_no_thread_or_port(kind, sim):
    def once():
        queue = EventQueue()
        source = open_source(DEVICE_URLS[kind], queue).start()
        assert source.wait_until(lambda: source.status == "connected", 5.0)
        assert queue.wait(5.0)                     # it delivered (what is open is in use)
        source.stop()
        assert not source.alive                    # stop() joined the reader: nothing to wait for
        return source

    once()
    before = counts()
    for _ in range(ROUNDS):
        once()
        assert counts() == before


def test_recording_takes_leaves_no_writer_thread_or_file_open(tmp_path, space):
    from puppeteer.pipeline.frame import Frame
    from puppeteer.face.controls import FaceState
    from puppeteer.takes.recorder import TakeRecorder
    recorder = TakeRecorder(space, tmp_path)
    state = FaceState(space)

    def once(n):
        recorder.out = tmp_path / f"take{n}.jsonl"
        assert recorder.start()
        for i in range(5):
            recorder.on_frame(Frame(i, i / 60.0, state))
        recorder.stop()

    once(0)
    before = counts()
    for n in range(1, ROUNDS + 1):
        once(n)
        assert counts() == before
    assert len(recorder.takes) == ROUNDS + 1


class GlObjects:
    """Wraps the factory methods of a moderngl context and keeps every object they return."""

    FACTORIES = ("buffer", "texture", "texture_array", "texture3d", "texture_cube", "depth_texture",
                 "renderbuffer", "depth_renderbuffer", "framebuffer", "program", "vertex_array",
                 "simple_vertex_array", "sampler", "query", "scope", "compute_shader")

    def __init__(self, ctx) -> None:
        self.ctx = ctx
        self.made: list = []
        for name in self.FACTORIES:
            original = getattr(ctx, name, None)
            if original is not None:
                setattr(ctx, name, self._wrap(original))

    def _wrap(self, original):
        def make(*args, **kwargs):
            obj = original(*args, **kwargs)
            self.made.append(obj)
            return obj
        return make

    def live(self) -> list:
        return [o for o in self.made if type(getattr(o, "mglo", None)).__name__ != "InvalidObject"]

    def restore(self) -> None:
        for name in self.FACTORIES:
            self.ctx.__dict__.pop(name, None)


def show_file(folder, frames_fps: int = 30) -> "os.PathLike":
    """A show with one device of each kind and the overlay on (so the GUI's objects count)."""
    from tools.soak.rig import without_record_action
    for name, shipped in (("midi.toml", resources.config_path("shows", "demo-nanokontrol2.toml")),
                          ("serial.toml", resources.config_path("mappings", "sliderbox8.toml")),
                          ("hid.toml", resources.config_path("mappings", "dualshock4.toml"))):
        (folder / name).write_text(without_record_action(shipped.read_text()))
    devices = "".join(f'\n[[device]]\nurl = "{DEVICE_URLS[k]}"\nmapping = "{k}.toml"\nlabel = "{k}"\n'
                      for k in ("midi", "serial", "hid"))
    path = folder / "show.toml"
    path.write_text(f'title = "hygiene"\n\n[window]\nsize = "320x180"\nmsaa = 0\nfps = {frames_fps}\n{devices}'
                    f'\n[overlay]\nvisible = true\n\n[record]\nfolder = "{folder / "takes"}"\n')
    return path


def test_the_live_app_releases_every_gl_object_it_made(gl_ctx, tmp_path, sim):
    from puppeteer.app.live import LiveApp
    from puppeteer.app.show import load_show
    from puppeteer.pipeline.surface import OffscreenSurface
    show = load_show(show_file(tmp_path))
    objects = GlObjects(gl_ctx)
    try:
        for _ in range(ROUNDS):
            surface = OffscreenSurface(show.size, ctx=gl_ctx)
            app = LiveApp(show, surface)
            app.run(3)
            assert gc.get_freeze_count() > 0         # start-up objects kept out of the collector
            app.close()
            surface.close()
            assert objects.made and objects.live() == []
    finally:
        objects.restore()


def _cli(argv, monkeypatch, ending):
    """Run ``puppeteer live`` in-process, ended by ``ending(app)`` after a few frames."""
    from puppeteer.app import live as live_module
    from puppeteer.cli.main import main
    original = live_module.LiveApp.run

    def run(self, frames=None, screenshot=None):
        original(self, 3)
        ending(self)
        return original(self, frames, screenshot)

    monkeypatch.setattr(live_module.LiveApp, "run", run)
    return main(["live", *argv])


def _ctrl_c(app):
    signal.raise_signal(signal.SIGINT)          # Python's own handler: KeyboardInterrupt here


@pytest.mark.parametrize("exit_by", ["frames", "ctrl-c"])
def test_live_offscreen_closes_threads_and_files_on_exit(exit_by, tmp_path, monkeypatch, sim):
    show = show_file(tmp_path)
    argv = ["--config", str(show), "--offscreen"] + (["--frames", "6"] if exit_by == "frames" else [])
    ending = _ctrl_c if exit_by == "ctrl-c" else (lambda app: None)
    # Python installs its KeyboardInterrupt handler only when SIGINT was not ignored at start-up,
    # and a job started in the background by a non-interactive shell (``.ci/run &``, nohup)
    # inherits SIGINT ignored: a Ctrl-C is what a terminal sends, so give the test the terminal's
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        assert _cli(argv, monkeypatch, ending) == 0
        before = counts()
        for _ in range(2):
            assert _cli(argv, monkeypatch, ending) == 0
            assert counts() == before
    finally:
        signal.signal(signal.SIGINT, previous)


WINDOW_RUN = """
import json, sys
import pytest
from tests import test_hygiene as h
mp = pytest.MonkeyPatch()
argv = ["--config", sys.argv[1], "--no-vsync"]
close = lambda app: app.surface.request_close()     # what the window's close button does
results = []
for _ in range(3):
    results.append([h._cli(argv, mp, close), *h.counts()])
print(json.dumps(results))
"""


def test_live_window_closes_threads_and_files_when_the_window_closes(xvfb_display, tmp_path):
    # a window cannot share a process with the session's headless context: its own process
    import json
    import subprocess
    import sys
    show = show_file(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(resources.folder("configs").parent), MIDO_BACKEND="puppeteer.inputs.midi.simbackend")
    done = subprocess.run([sys.executable, "-c", WINDOW_RUN, str(show)], capture_output=True, text=True,
                          env=env, timeout=120, cwd=str(resources.folder("configs").parent))
    assert done.returncode == 0, done.stderr[-2000:]
    results = json.loads(done.stdout.strip().splitlines()[-1])
    assert [r[0] for r in results] == [0, 0, 0]               # each run ended cleanly
    assert results[1][1:] == results[0][1:] == results[2][1:]   # same threads and files each time
