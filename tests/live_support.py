"""Helpers for the live-app tests: show files with a simulated controller, an offscreen app on
the session's GL context, and image regions."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from puppeteer.app.show import load_show
from puppeteer.pipeline.surface import OffscreenSurface, read_image

SIZE = (480, 270)

MAPPING = '''title = "test rig"
device = "nanokontrol2"

[[map]]
control = "fader1"
targets = ["zygomatic_major_left", "zygomatic_major_right"]

[[map]]
control = "fader4"
target = "jaw_open"

[[map]]
control = "record"
action = "record"
'''


def show_text(script: Path | None = None, extra: str = "") -> str:
    url = f"sim:nanokontrol2?pattern=script&script={script}" if script else "sim:nanokontrol2?pattern=random&rate=5&seed=1"
    return f'''title = "test show"

[window]
size = "{SIZE[0]}x{SIZE[1]}"
msaa = 0

[[device]]
url = "{url}"
mapping = "rig.toml"
label = "sim faders"

[presets.smile]
zygomatic_major_left = 0.9
zygomatic_major_right = 0.9

[record]
folder = "takes"

[blink]
auto = false
{extra}'''


def write_show(folder: Path, script_lines: list[str] | None = None, extra: str = "") -> Path:
    (folder / "rig.toml").write_text(MAPPING)
    script = None
    if script_lines is not None:
        script = folder / "faders.txt"
        script.write_text("\n".join(script_lines) + "\n")
    path = folder / "show.toml"
    path.write_text(show_text(script, extra))
    return path


def make_app(show_path: Path, ctx, **kwargs):
    from puppeteer.app.live import LiveApp
    show = load_show(show_path)
    surface = OffscreenSurface(show.size, ctx=ctx)
    app = LiveApp(show, surface, **kwargs)
    app.watcher.interval = 0.0
    app.reload_in_background = False     # an edit applies in the very next frame (one step)
    return app


def pixels(app) -> np.ndarray:
    return np.asarray(read_image(app.surface.fbo), dtype=np.int16)


def settle(app, events: int, timeout: float = 5.0, frames: int = 3) -> None:
    """Wait until the queue has seen ``events`` events (the simulator played), then draw."""
    import time
    deadline = time.monotonic() + timeout
    while app.queue.accepted < events and time.monotonic() < deadline:
        app.queue.wait(0.05)
    for _ in range(frames):
        app.loop.step()
