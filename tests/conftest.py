"""Shared fixtures. The head is built once per session (and cached on disk between runs).
The input and mapping tests get the simulated MIDI backend, the control space and a face state;
the GL tests one headless context, the egg test head (tests/headless.py), a renderer per module
and a private X server; the take tests an OpenFace 2 clip written by the tests
(tests/openface_support.py).

Under pytest-xdist (``-n 2``) each worker process gets one OpenBLAS/OpenMP thread and one
llvmpipe rasteriser thread, set here before numpy or GL are loaded: with two workers on two
cores that is already all the parallelism there is, and each library's own threads fighting
over the cores made the parallel suite no faster than the serial one (the batch pool does the
same for its workers, puppeteer/batch/pool.py). A serial run and variables the user set are
left alone."""

import os
import sys

# Bytecode is cached for the suite even where PYTHONDONTWRITEBYTECODE is set (container images
# set it): the suite starts about eighty interpreters (the CLI tests, the batch and cluster
# workers, the live windows), and without cached bytecode each compiled the package again, about
# 1.5 s of CPU per `puppeteer export`, and each xdist worker rewrote every test module's asserts
# again (collection 22 s instead of 7.5 s). The cache is __pycache__ in this checkout (ignored
# by git); a checkout that cannot be written to is only slower, as before.
if os.environ.pop("PYTHONDONTWRITEBYTECODE", None) is not None:
    sys.dont_write_bytecode = False

if "PYTEST_XDIST_WORKER" in os.environ:
    for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "LP_NUM_THREADS"):
        os.environ.setdefault(_name, "1")

import pytest  # noqa: E402 - after the thread counts, which must be set before numpy loads

from puppeteer.face.controls import FaceState  # noqa: E402
from puppeteer.inputs.midi import simbackend  # noqa: E402
from puppeteer.mapping.space import mapping_space  # noqa: E402


@pytest.fixture(scope="session")
def head():
    from puppeteer.face.head import build_head
    return build_head(0)


@pytest.fixture
def sim():
    """The simulated MIDI backend, emptied before and after each test."""
    simbackend.reset()
    yield simbackend
    simbackend.reset()


@pytest.fixture
def space():
    return mapping_space()


@pytest.fixture
def state(space):
    return FaceState(space)


@pytest.fixture(scope="session")
def openface_csv(tmp_path_factory):
    """An OpenFace 2 FeatureExtraction CSV with smiles and blinks at known times (openface_support)."""
    from tests.openface_support import write_openface
    return write_openface(tmp_path_factory.mktemp("openface") / "clip.csv")


_SESSION_GL: list = []      # the gl_ctx context once made (the cli fixture makes it current again)


@pytest.fixture(scope="session")
def gl_ctx():
    """One headless EGL context for the whole session (creating one takes tens of ms)."""
    from puppeteer.render.context import headless_context
    ctx = headless_context()
    _SESSION_GL.append(ctx)
    yield ctx
    _SESSION_GL.remove(ctx)
    ctx.release()


@pytest.hookimpl(hookwrapper=True)
def pytest_fixture_setup(fixturedef, request):
    """Make the session's context current before any fixture that takes ``gl_ctx`` builds its GL
    objects. A module- or session-scoped fixture (a module's renderer) is set up before the
    function-scoped ``_gl_ctx_current`` below runs, and a test of another module in this worker
    may have left another context current, or none (a command run in-process that made and
    released its own): the fixture's objects would then belong to no context the tests draw in."""
    if "gl_ctx" in fixturedef.argnames and _SESSION_GL:
        _SESSION_GL[0].__enter__()
    yield


@pytest.fixture(autouse=True)
def _gl_ctx_current(request):
    """Make the session's context current for each test that uses it: a test before it in the
    same process may have made another one current (a batch run draws in its own thread's
    context), and moderngl calls whichever context is current."""
    if "gl_ctx" in request.fixturenames:
        request.getfixturevalue("gl_ctx").__enter__()
    yield


@pytest.fixture(scope="session")
def egg():
    """The ellipsoid test head (tests/headless.py; the real head is ``head``)."""
    from tests.headless import egg_head
    return egg_head()


@pytest.fixture(scope="module")
def render_mesh(head):
    """The mesh the module's ``renderer`` draws: the real head unless the module overrides this."""
    return head


@pytest.fixture(scope="module")
def renderer(request, gl_ctx, render_mesh):
    """An OffscreenRenderer of ``render_mesh`` at the module's ``SIZE``, shared by its tests."""
    from puppeteer.render.offscreen import OffscreenRenderer
    gl_ctx.__enter__()                  # current for the objects it makes (see _gl_ctx_current)
    r = OffscreenRenderer(render_mesh, request.module.SIZE, ctx=gl_ctx)
    yield r
    r.release()


@pytest.fixture(scope="session")
def xvfb_display():
    """A private Xvfb server on a free display, DISPLAY pointing at it for the session.

    Xvfb picks the display itself (-displayfd) and writes its number once it accepts
    connections, so the fixture waits on that pipe instead of sleeping. A missing Xvfb fails
    the tests that use this (CI installs it), it is never a skip.
    """
    import os
    import select
    import subprocess

    read_fd, write_fd = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "640x480x24", "-nolisten", "tcp"],
        pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    text = b""
    try:
        while not text.endswith(b"\n"):
            ready, _, _ = select.select([read_fd], [], [], 20.0)
            chunk = os.read(read_fd, 32) if ready else b""
            if not chunk:
                raise RuntimeError(f"Xvfb did not report a display (exit status {server.poll()})")
            text += chunk
    finally:
        os.close(read_fd)
    old = os.environ.get("DISPLAY")
    os.environ["DISPLAY"] = ":" + text.decode().strip()
    try:
        yield os.environ["DISPLAY"]
    finally:
        if old is None:
            os.environ.pop("DISPLAY", None)
        else:
            os.environ["DISPLAY"] = old
        server.terminate()
        server.wait(timeout=10)


@pytest.fixture
def cli(capsys):
    """``puppeteer ARGS`` run in this process, its result shaped as ``subprocess.run`` gives it
    (returncode, stdout, stderr): the command's own ``main``, its output and exit status, without
    the two seconds of CPU a fresh interpreter spends importing the package. For what a command
    says and returns; every command keeps at least one test through ``python -m puppeteer``
    (tests/takes_support.run_cli and the like), the path a user takes.

    A command that draws makes and releases a context of its own, which leaves no context
    current; the session's (gl_ctx) is made current again afterwards, as it was when the command
    ran in another process: a module's GL fixture made next draws in it."""
    import subprocess

    from puppeteer.cli.main import main

    def run(*argv) -> subprocess.CompletedProcess:
        args = [str(a) for a in argv]
        capsys.readouterr()
        try:
            code = main(args)
        except SystemExit as exc:           # argparse's own errors, as the interpreter exits
            code = exc.code if isinstance(exc.code, int) else 1
        finally:
            for ctx in _SESSION_GL:
                ctx.__enter__()
        out, err = capsys.readouterr()
        return subprocess.CompletedProcess(["puppeteer", *args], code, out, err)
    return run
