"""``puppeteer play``: a take in a window with a transport, or offscreen on a fixed clock.

The window: a GlfwWindow drawn by FrameRenderer every frame from the TakePlayer's state, the
transport driven by keys (listed in ``KEYS``; the window title shows position, speed and loop)
and the wall clock. Offscreen: the same player and renderer on a fixed-step clock, frame ``i``
at ``i / fps`` seconds of the loop, so the frames are the same on every run; the transport
settings (start, speed, loop) apply the same way. The live app's frame loop will host the player
as one of its state sources; this module is the stand-alone player.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.takes.player import TakePlayer
from puppeteer.takes.render import TakeRenderer, head_camera
from puppeteer.takes.take import Take
from puppeteer.takes.transport import Transport

KEYS = {
    "space": "play / pause", "left / right": "seek -1 / +1 s (shift: 5 s)", "home / end": "start / end",
    "l": "loop on / off", "- / =": "half / double speed", "1": "normal speed", "r": "reverse",
    "escape / q": "quit",
}
SPEEDS = (0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0)


@dataclass
class PlayOptions:
    size: tuple[int, int] = (1280, 720)
    samples: int = 4
    speed: float = 1.0
    loop: bool = False
    start: float = 0.0
    view: str = "front"
    rig: object = None          # a FaceRig to play on (``--face RIGDIR``); None: the default head


def key_action(transport: Transport, key: str, now: float, shift: bool = False) -> bool:
    """Apply one transport key (names as in KEYS); False for 'quit'."""
    step = 5.0 if shift else 1.0
    if key == "space":
        transport.toggle(now)
    elif key == "left":
        transport.nudge(-step, now)
    elif key == "right":
        transport.nudge(step, now)
    elif key == "home":
        transport.seek(0.0, now)
    elif key == "end":
        transport.seek(transport.duration, now)
    elif key == "l":
        transport.set_loop(not transport.loop, now)
    elif key in ("-", "="):
        magnitude = abs(transport.speed)
        i = min(range(len(SPEEDS)), key=lambda k: abs(SPEEDS[k] - magnitude))
        i = max(0, i - 1) if key == "-" else min(len(SPEEDS) - 1, i + 1)
        transport.set_speed(SPEEDS[i] * (1 if transport.speed >= 0 else -1), now)
    elif key == "1":
        transport.set_speed(1.0, now)
    elif key == "r":
        transport.set_speed(-transport.speed, now)
    elif key in ("escape", "q"):
        return False
    return True


def status_line(transport: Transport, now: float) -> str:
    state = "playing" if transport.playing else "paused"
    return (f"{transport.position(now):6.2f} / {transport.duration:.2f} s  {state}  speed {transport.speed:g}x"
            f"{'  loop' if transport.loop else ''}")


def play_offscreen(take: Take, frames: int, fps: float = 60.0, options: PlayOptions | None = None,
                   screenshot: Path | None = None) -> list[str]:
    """Play ``frames`` frames headless on a fixed clock; returns the frame hashes (sha1 hex)."""
    import hashlib
    options = options or PlayOptions()
    transport = Transport(take.duration, options.speed, options.loop, start=options.start)
    player = TakePlayer(take, transport)
    state = FaceState(take.space)
    hashes = []
    raw = b""
    with TakeRenderer(options.size, options.view, options.samples, rig=options.rig) as renderer:
        for i in range(frames):
            player.apply(i / fps, state)
            raw = renderer.render_raw(state)
            hashes.append(hashlib.sha1(raw).hexdigest())
        if screenshot is not None:
            from PIL import Image

            from puppeteer.takes.render import flip
            Image.fromarray(np.ascontiguousarray(flip(raw, renderer.size)), "RGB").save(screenshot)
    return hashes


def play_window(take: Take, options: PlayOptions | None = None, title: str = "puppeteer play",
                exit_at_end: bool = False, max_frames: int | None = None) -> int:
    """Play in a GLFW window until closed (or the end, with ``exit_at_end``); returns frames drawn."""
    import glfw  # key input: the live app's window input replaces this once its loop hosts takes

    from puppeteer.render.frame import FrameRenderer
    from puppeteer.render.offscreen import portrait_points
    from puppeteer.render.camera import Camera
    from puppeteer.render.scene import FaceScene
    from puppeteer.render.window import GlfwWindow

    options = options or PlayOptions()
    rig = options.rig if options.rig is not None else default_rig(0)
    transport = Transport(take.duration, options.speed, options.loop, start=options.start)
    player = TakePlayer(take, transport)
    state = FaceState(take.space)
    names = {glfw.KEY_SPACE: "space", glfw.KEY_LEFT: "left", glfw.KEY_RIGHT: "right", glfw.KEY_HOME: "home",
             glfw.KEY_END: "end", glfw.KEY_L: "l", glfw.KEY_MINUS: "-", glfw.KEY_EQUAL: "=", glfw.KEY_1: "1",
             glfw.KEY_R: "r", glfw.KEY_ESCAPE: "escape", glfw.KEY_Q: "q"}
    drawn = 0
    with GlfwWindow(options.size, title=title) as window:
        def on_key(_handle, key, _scancode, action, mods):
            if action in (glfw.PRESS, glfw.REPEAT) and key in names:
                if not key_action(transport, names[key], time.monotonic(), bool(mods & glfw.MOD_SHIFT)):
                    window.request_close()

        glfw.set_key_callback(window.handle, on_key)
        size = window.framebuffer_size
        scene = FaceScene(window.ctx, rig.mesh)
        frames = FrameRenderer(window.ctx, size, options.samples)
        base = Camera.preset(options.view, portrait_points(rig.mesh), aspect=size[0] / size[1])
        vertices = np.empty_like(rig.mesh.vertices)
        shown = ""
        try:
            while not window.should_close and (max_frames is None or drawn < max_frames):
                window.poll_events()
                now = time.monotonic()
                player.apply(now, state)
                rig.solve(state, out=vertices)
                scene.update(vertices, rig.normals(vertices))
                pose = scene.eyes.gaze_rotations(state.get("gaze_x"), state.get("gaze_y")) if scene.eyes else None
                frames.render(scene, head_camera(base, state), pose, dst=window.fbo)
                window.swap()
                drawn += 1
                line = status_line(transport, now)
                if line != shown:
                    glfw.set_window_title(window.handle, f"{title}  {line}")
                    shown = line
                if exit_at_end and transport.finished(now):
                    break
        finally:
            frames.release()
            scene.release()
    return drawn
