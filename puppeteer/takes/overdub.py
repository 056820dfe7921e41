"""A take playing underneath live input: the player and transport the live app plays.

``puppeteer play`` and a show's ``[take]`` table (docs/live.md) both end here: the take is
loaded (a take file or an OpenFace .csv), a ``Transport`` is set up on the frame loop's clock and
a ``TakePlayer`` in the asked mode becomes the first of the loop's state sources, so the mapping
engine's live values are in the state before it writes (``override`` leaves a control the
performer moved alone until it rests, ``add`` sums and clips) and the presets, blinks and cursor
gaze act on top of it.
"""

from __future__ import annotations

from puppeteer.takes.player import TakePlayer
from puppeteer.takes.take import Take
from puppeteer.takes.transport import Transport


def take_player(take: Take, mode: str = "take", loop: bool = False, speed: float = 1.0, start: float = 0.0,
                playing: bool = True, release: float = 0.5) -> tuple[TakePlayer, Transport]:
    """A player of ``take`` in ``mode`` and its transport (UserError for a bad mode or speed)."""
    transport = Transport(take.duration, speed, loop, playing, start)
    return TakePlayer(take, transport, mode, release=release), transport


def show_take(spec) -> tuple[TakePlayer, Transport]:
    """The player and transport of a show's ``[take]`` (``puppeteer.app.show.TakeSpec``)."""
    from puppeteer.takes.load import load_any  # noqa: PLC0415 - the take loaders only when a show plays a take
    take = load_any(spec.path)
    return take_player(take, spec.mode, spec.loop, spec.speed, spec.start, spec.play, spec.release)

