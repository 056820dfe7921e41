"""``puppeteer play``: the live app with a take and no devices, in its window or offscreen.

There is one frame loop: playback is a ``LiveApp`` (``puppeteer.app.live``) whose take player is
its first state source and whose ``Transport`` the keys (``TRANSPORT_KEYS``, listed in the help
overlay), the panel's transport bar and the overlay's status line share. So the window, the
overlay, the control panel (the take can be nudged by hand: the player runs in ``take`` mode,
the panel's slider writes until the next frame), screenshots, fullscreen, the camera's orbit
and zoom and the offscreen mode are the live app's own. Automatic blinking is off (a take has
its own blinks).

Offscreen the loop runs on a ``FixedClock``: frame ``i`` is drawn at ``i / fps`` seconds of the
loop, so the transport visits the same take times on every run and (with the overlay hidden,
it shows frame times) the frames are the same.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from puppeteer.app.keys import DEFAULT_KEYS, DESCRIPTIONS
from puppeteer.app.live import LiveApp
from puppeteer.app.show import Show
from puppeteer.errors import UserError
from puppeteer.inputs.midi import backend
from puppeteer.takes.mtcsync import MtcChase, MtcOut
from puppeteer.takes.overdub import take_player
from puppeteer.takes.take import Take
from puppeteer.takes.transport import COMMANDS
from puppeteer.timecode.smpte import DEFAULT_RATE, parse_rate

#: the keys of the transport (the live app's defaults; a show's [keys] can rebind them)
TRANSPORT_KEYS = {key: action for key, action in DEFAULT_KEYS.items() if action.partition(":")[0] in COMMANDS}


@dataclass
class PlayOptions:
    size: tuple[int, int] = (1280, 720)
    samples: int = 4
    speed: float = 1.0
    loop: bool = False
    start: float = 0.0
    view: str = "front"
    overlay: bool = True
    panel: bool = True
    paused: bool = False
    rig: object = None          # a FaceRig to play on (``--face RIGDIR``); None: the default head
    outputs: tuple = ()         # OutputSpecs (``--output``): each played frame is sent there too
    mtc_out: str | None = None  # a MIDI output port: send MIDI Time Code for the take (a DAW follows)
    chase_mtc: str | None = None  # a MIDI input port: follow the MIDI Time Code a DAW sends
    timecode_rate: str | None = None  # the MTC rate for a take without a start timecode (default 30)


def key_lines() -> list[str]:
    """'space: play/pause the take', ... for the command's first lines."""
    out = []
    for key, action in TRANSPORT_KEYS.items():
        base, _, arg = action.partition(":")
        what = DESCRIPTIONS.get(action) or (f"{DESCRIPTIONS.get(base, base)} {arg}" + (" s" if base == "seek" else ""))
        out.append(f"{key} {what}")
    return out


def play_show(options: PlayOptions, title: str):
    """The show ``puppeteer play`` performs: no devices, the take's window, no automatic blinks."""

    return Show(path=None, title=title, size=options.size, msaa=options.samples, view=options.view,
                overlay=options.overlay, panel=options.panel, auto_blink=False, outputs=tuple(options.outputs))


def play(take: Take, surface, options: PlayOptions | None = None, clock=None, frames: int | None = None,
         screenshot: Path | None = None, exit_at_end: bool = False, title: str = "") -> int:
    """Play ``take`` on ``surface`` (a WindowSurface or OffscreenSurface) until quit, closed,
    ``frames`` frames ran (the last written to ``screenshot``) or, with ``exit_at_end``, the take
    ended; returns the frames drawn. ``clock``: a FixedClock for deterministic frames."""

    options = options or PlayOptions()
    name = take.path.name if take.path is not None else "take"
    app = LiveApp(play_show(options, title or f"puppeteer play {name}"), surface, clock=clock, rig=options.rig)
    try:
        player, transport = take_player(take, "take", options.loop, options.speed, options.start,
                                        playing=not options.paused)
        app.play_take(player, transport, name)
        sync_mtc(app, take, transport, options)
        if exit_at_end:
            def quit_at_end() -> None:
                if transport.finished(app.loop.time):
                    app.quit()
            app.loop.before.append(quit_at_end)
        return app.run(frames, screenshot)
    finally:
        app.close()


def sync_mtc(app, take: Take, transport, options: PlayOptions) -> None:
    """Open ``--mtc-out`` and ``--chase-mtc`` ports for ``transport`` (UserError when the port
    cannot be opened, naming the ports there are)."""
    if options.mtc_out is None and options.chase_mtc is None:
        return
    tc = take.timecode
    rate = tc.rate if tc is not None else parse_rate(options.timecode_rate or DEFAULT_RATE)
    start = tc.time if tc is not None else 0.0
    loop_time = lambda: app.loop.time                                       # noqa: E731
    try:
        if options.mtc_out is not None:
            port = backend.open_output(options.mtc_out)
            app.loop.hooks.append(MtcOut(port, rate, transport, loop_time, start))
            app.messages.say(f"MTC out on {options.mtc_out!r} at {rate.name} fps from {tc or '00:00:00:00'}", "info")
        if options.chase_mtc is not None:
            chase = MtcChase(transport, loop_time, rate, start)
            chase.port = backend.open_input(options.chase_mtc, chase.feed)
            app.loop.sources.insert(0, chase)           # before the take player reads the transport
            app.messages.say(f"chasing MTC on {options.chase_mtc!r}", "info")
    except backend.MidiUnavailable as exc:
        raise UserError(f"{exc}; {backend.port_list()}") from None

