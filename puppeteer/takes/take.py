"""A take in memory: its header, the face state of every frame as one array, and its events.

``values[i, j]`` is the level of ``targets[j]`` at ``times[i]``; keeping the frames as one
float64 array makes sampling, CSV export and comparisons plain numpy. The control space of a
take is the current default one, extended by any expression or action-unit names the take
carries and the current configs lack (an OpenFace clip brings its AUs along), so every state
the take holds can be set on a FaceState. Control names the current rig no longer has are
listed in ``unplayable`` rather than failing the load.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from puppeteer.errors import UserError
from puppeteer.face.controls import ControlSpace, FaceState
from puppeteer.inputs.events import ControlEvent
from puppeteer.mapping.space import mapping_space
from puppeteer.timecode.smpte import from_seconds, parse_rate, parse_timecode


@dataclass(frozen=True)
class TakeEvent:
    """A raw control event of a take: the frame it was drained for and its take time."""

    frame: int
    time: float
    event: ControlEvent


def space_for(targets: list[str], base: ControlSpace | None = None) -> tuple[ControlSpace, list[str]]:
    """The control space that can hold ``targets`` and the targets it cannot.

    Expression and AU names are added only while the configs define none of that kind (the
    expression layer must see exactly its own vocabulary once it has one); unknown controls, and
    names outside a defined vocabulary, are returned as unplayable.
    """
    base = base or mapping_space()
    expressions, aus, unknown = list(base.expressions), list(base.action_units), []
    for target in targets:
        kind, _, name = target.partition(":")
        if name and kind in ("expression", "au"):
            known, defined = (expressions, base.expressions) if kind == "expression" else (aus, base.action_units)
            if name not in known:
                (unknown.append(target) if defined else known.append(name))
        elif not name and target not in base.index:
            unknown.append(target)
    if len(expressions) == len(base.expressions) and len(aus) == len(base.action_units):
        return base, unknown
    return ControlSpace(base.controls, tuple(expressions), tuple(aus)), unknown


@dataclass
class Take:
    header: dict
    targets: list[str]
    times: np.ndarray                       # (F,) seconds, non-decreasing
    values: np.ndarray                      # (F, T) levels in the order of targets
    events: list[TakeEvent] = field(default_factory=list)
    gaps: list[dict] = field(default_factory=list)
    complete: bool = False                  # closed cleanly and every count matches
    problems: list[str] = field(default_factory=list)
    path: Path | None = None

    def __post_init__(self) -> None:
        self.space, self.unplayable = space_for(self.targets)

    @property
    def fps(self) -> float:
        return float(self.header.get("fps") or 60.0)

    @property
    def n_frames(self) -> int:
        return len(self.times)

    @property
    def timecode(self):
        """The SMPTE timecode (``timecode/smpte.py``) of the first frame, from the header's
        ``timecode`` and ``timecode_rate``; None for a take without one (an OpenFace clip, a take
        from before timecodes) or with one that does not parse (a note in ``problems``)."""
        text = self.header.get("timecode")
        if not text:
            return None
        try:
            return parse_timecode(str(text), parse_rate(self.header.get("timecode_rate") or "30"))
        except UserError as exc:
            if str(exc) not in self.problems:
                self.problems.append(f"header timecode ignored: {exc}")
            return None

    def timecode_at(self, i: int):
        """The timecode of frame ``i`` (start + its time), None without a start timecode."""
        start = self.timecode
        if start is None:
            return None
        return from_seconds(start.time + float(self.times[i] - self.times[0]) + 1e-4, start.rate)

    @property
    def duration(self) -> float:
        """Seconds from the first to the last frame."""
        return float(self.times[-1] - self.times[0]) if len(self.times) else 0.0

    @property
    def playable(self) -> list[tuple[int, str]]:
        """(column, target) of every target a FaceState of ``space`` can hold."""
        bad = set(self.unplayable)
        return [(j, t) for j, t in enumerate(self.targets) if t not in bad]

    def state(self, i: int, state: FaceState | None = None) -> FaceState:
        """The face state of frame ``i`` (into ``state`` if given, which is first set to neutral)."""
        state = state if state is not None else FaceState(self.space)
        state.neutral()
        row = self.values[i]
        for j, target in self.playable:
            state.set(target, row[j])
        return state

    def column(self, target: str) -> np.ndarray:
        """(F,) levels of one target over the take."""
        return self.values[:, self.targets.index(target)]

    def summary(self) -> str:
        kind = self.header.get("source", {}).get("kind", "take")
        state = "complete" if self.complete else "incomplete"
        return (f"{self.n_frames} frames, {self.duration:.2f} s at {self.fps:g} fps, {len(self.events)} events, "
                f"{kind}, {state}")
