"""Presets and neutral, eased: the face glides to a stored expression instead of jumping.

A preset is a set of target levels (``[presets.smile]`` in a show file, or one expression at full
intensity); recalling it means *neutral plus those levels*. ``PresetPlayer`` is a state source:
after ``recall`` it blends every control level and expression intensity from where the face was
to the preset over ``ease`` seconds (smoothstep), writing the face state each frame until it
arrives. Mappings then take over again by their soft-takeover mode, because the face no longer
holds what they last wrote (see ``MappingEngine``).
"""

from __future__ import annotations

import numpy as np

from puppeteer.face.controls import FaceState


class PresetPlayer:
    """A StateSource easing the face to a preset or to neutral."""

    def __init__(self, presets: dict[str, dict[str, float]] | None = None, ease: float = 0.3) -> None:
        self.presets = dict(presets or {})
        self.ease = float(ease)
        self.active: str | None = None
        self._start: float | None = None
        self._from: FaceState | None = None
        self._to: FaceState | None = None
        self._pending: tuple[str, dict[str, float] | None] | None = None

    def names(self) -> list[str]:
        return list(self.presets)

    def levels_of(self, name: str, space) -> dict[str, float]:
        """The preset's levels; an expression name not defined as a preset is that expression
        at full intensity (``preset:happiness``)."""
        if name in self.presets:
            return self.presets[name]
        target = name if name.startswith("expression:") else f"expression:{name}"
        space.check_target(target)      # UserError naming the expressions
        return {target: 1.0}

    def recall(self, name: str, levels: dict[str, float] | None = None) -> None:
        """Start easing to preset ``name`` (or to ``levels``; ``{}`` with name 'neutral' is
        neutral) from the next frame on."""
        self._pending = (name, dict(levels) if levels is not None else None)

    def neutral(self) -> None:
        self.recall("neutral", {})

    def apply(self, time: float, state: FaceState) -> None:
        if self._pending is not None:
            name, levels = self._pending
            self._pending = None
            if levels is None:
                levels = self.levels_of(name, state.space)
            target = FaceState(state.space)
            for key, value in levels.items():
                target.set(key, value)
            self._from, self._to, self._start, self.active = state.copy(), target, time, name
        if self._to is None:
            return
        assert self._from is not None and self._start is not None     # set with _to
        w = 1.0 if self.ease <= 0 else min(1.0, max(0.0, (time - self._start) / self.ease))
        w = w * w * (3.0 - 2.0 * w)
        np.copyto(state.levels, self._from.levels + (self._to.levels - self._from.levels) * w)
        names = set(self._from.expressions) | set(self._to.expressions)
        state.expressions.clear()
        for name in names:
            a, b = self._from.expressions.get(name, 0.0), self._to.expressions.get(name, 0.0)
            value = a + (b - a) * w
            if value:
                state.expressions[name] = value
        aus = set(self._from.action_units) | set(self._to.action_units)
        state.action_units.clear()
        for name in aus:
            a, b = self._from.action_units.get(name, 0.0), self._to.action_units.get(name, 0.0)
            value = a + (b - a) * w
            if value:
                state.action_units[name] = value
        if w >= 1.0:
            self._from = self._to = None

    @property
    def easing(self) -> bool:
        return self._to is not None or self._pending is not None

    def close(self) -> None:
        pass
