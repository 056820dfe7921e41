"""Control events + a mapping -> a take: play events through the real mapping engine on a fixed clock.

This is how a take's raw events are remapped later (a new mapping, the same performance) and how
a MIDI file becomes something to play, render or export: the events go, in time order, to a
MappingEngine (the one the live app uses: curves, smoothing, envelopes, takeover), stepped once
per frame at exactly ``i / fps`` seconds, and the face state after each step is the frame. The
clock is the events' own (seconds from the start), so the result is the same on every run.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.inputs.events import ControlEvent
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.space import mapping_space
from puppeteer.takes import format as fmt
from puppeteer.takes.take import Take, TakeEvent


#: seconds within which an event counts as on a frame's time (float rounding, not timing)
EPSILON = 1e-9

#: frames a remapped take may hold (each a level per target, ~1 KB): 4.6 hours at 60 fps
MAX_FRAMES = 1_000_000


def take_from_events(events: list[ControlEvent], mappings: list[Path], fps: float = 60.0, tail: float = 1.0,
                     source: dict | None = None, space=None) -> Take:
    """A take of ``events`` (timestamps in seconds from 0) played through ``mappings``.

    Frames run from 0 to ``tail`` seconds after the last event (envelopes and smoothing settle).
    Raises UserError (one line) for a bad mapping file.
    """
    space = space or mapping_space()
    state = FaceState(space)
    engine = MappingEngine(state)
    mapping = engine.load(*mappings)
    events = sorted(events, key=lambda e: e.timestamp)
    end = (events[-1].timestamp if events else 0.0) + tail
    n = int(np.floor(end * fps + 1e-9)) + 1
    if n > MAX_FRAMES:
        raise UserError(f"the events last {end:.0f} s: {n} frames at {fps:g} fps, more than {MAX_FRAMES:,} "
                        "(the limit of a remapped take)")
    targets = fmt.targets_of(space)
    controls = len(space.controls)
    values = np.empty((n, len(targets)))
    taken: list[TakeEvent] = []
    k = 0
    for i in range(n):
        t = i / fps
        batch = []
        # an event stamped at a frame's time is that frame's, however its seconds were rounded
        # (a MIDI file's ticks through a tempo map, a take's times snapped to ticks)
        while k < len(events) and events[k].timestamp <= t + EPSILON:
            batch.append(events[k])
            taken.append(TakeEvent(i, events[k].timestamp, events[k]))
            k += 1
        engine.step(batch, t)
        values[i, :controls] = state.levels
        for j, target in enumerate(targets[controls:], controls):
            values[i, j] = state.get(target)
    header = fmt.header(space, fps, fmt.rig_identity(default_rig(0)), fmt.mapping_info(mapping),
                        source or {"kind": "events"})
    return Take(header, targets, np.arange(n) / fps, values, taken, complete=True)


def remap(take: Take, mappings: list[Path], fps: float | None = None) -> Take:
    """The take's raw events played through other mappings (frames re-made at ``fps``)."""
    events = [ControlEvent(e.event.device, e.event.control, e.event.raw, e.event.value, max(0.0, e.time),
                           e.event.kind, e.event.relative, e.event.velocity) for e in take.events]
    return take_from_events(events, mappings, fps or take.fps,
                            source={"kind": "remap", "from": str(take.path) if take.path else None})
