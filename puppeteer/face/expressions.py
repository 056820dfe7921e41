"""The expression layer: a FaceState's controls, emotions and action units to final control levels.

Every path that poses the face (render, export, live, the input mappings) writes a FaceState and
hands it to ``FaceRig.solve``, which calls ``ExpressionLayer.resolve``, so emotions and AUs mean
the same everywhere. The order, and how the sources meet:

1. emotions -> requested AU intensities and control levels (the rules of puppeteer.face.emotions:
   onsets, suppression, maximum over emotions);
2. AU intensities = max(AUs set directly, AUs requested by emotions);
3. AUs -> control levels (configs/action_units.toml, fuzzy OR over AUs sharing a control);
4. each control = max(its level set directly, what the AUs ask, what emotions ask of it
   directly), then clipped to the control's valid range.

Maximum between the sources keeps a performer in charge: a slider set to 0.4 means "at least
0.4", an emotion can only add to it and never fights it, and turning every source but one down
leaves exactly that one. With no emotion or AU set, resolve is the identity on the levels.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np

from puppeteer import resources
from puppeteer.errors import UserError, unknown_name
from puppeteer.face import action_units, emotions
from puppeteer.face.controls import ControlSpace, FaceState


class ExpressionLayer:
    """Emotion rules and the AU table bound to one control space."""

    def __init__(self, space: ControlSpace, aus: action_units.ActionUnits, rules: emotions.EmotionRules) -> None:
        self.space = space
        self.aus = aus
        self.rules = rules
        self.n_aus = len(aus.names)
        self.au_index = {name: i for i, name in enumerate(aus.names)}
        self.emotion_index = {name: i for i, name in enumerate(rules.names)}
        self.low = np.array([c.low for c in space.controls])
        self.high = np.array([c.high for c in space.controls])
        self._last: tuple[tuple, np.ndarray] | None = None

    def requests(self, state: FaceState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(AU intensities (A,), AU-driven levels (C,), emotion-driven levels (C,)) of ``state``."""
        e = np.zeros(len(self.rules.names))
        for name, value in state.expressions.items():
            if name not in self.emotion_index:
                raise unknown_name("expression", name, self.emotion_index)
            e[self.emotion_index[name]] = value
        asked = self.rules.evaluate(e) if e.any() else np.zeros(self.rules.n_targets)
        au = asked[: self.n_aus].copy()
        for name, value in state.action_units.items():
            if name not in self.au_index:
                raise unknown_name("action unit", name, self.au_index)
            i = self.au_index[name]
            au[i] = max(au[i], value)
        return au, self.aus.to_controls(au), asked[self.n_aus:]

    def resolve(self, state: FaceState) -> np.ndarray:
        """(C,) final control levels in ``space`` order (a new array; the state is not changed)."""
        if not (state.expressions or state.action_units):
            return state.levels.copy()
        # the frame loop solves a state and its outputs (VMC, OSC) read the same state in the
        # same frame: the last result is kept, so the second reader pays a comparison only
        key = (state.levels.tobytes(), tuple(state.expressions.items()), tuple(state.action_units.items()))
        last = self._last
        if last is not None and last[0] == key:
            return last[1].copy()
        levels = self._resolve(state)
        self._last = (key, levels.copy())
        return levels

    def _resolve(self, state: FaceState) -> np.ndarray:
        _, from_aus, from_emotions = self.requests(state)
        ask = np.maximum(from_aus, from_emotions)
        # only what a request asks for is raised: a signed control (gaze, head) below 0 that no
        # AU or emotion drives keeps its level instead of being lifted to the request's 0
        levels = np.where(ask > 0, np.maximum(state.levels, ask), state.levels)
        return np.clip(levels, self.low, self.high)

    def resolved(self, state: FaceState) -> dict[str, float]:
        """{control: level} of every control away from rest after resolving (notes, logs)."""
        levels = self.resolve(state)
        return {c.name: float(v) for c, v in zip(self.space.controls, levels) if v != c.rest}


def targets(space: ControlSpace, au_names: tuple[str, ...]) -> dict[str, tuple[int, ...]]:
    """Rule name -> target indices: AUs first (0..A-1), then controls (A + control index).

    Paired muscles may be named without their side; a side-less name means both.
    """
    out: dict[str, tuple[int, ...]] = {name: (i,) for i, name in enumerate(au_names)}
    a = len(au_names)
    for c in space.controls:
        out[c.name] = (a + space.index[c.name],)
        for suffix in ("_right", "_left"):
            if c.name.endswith(suffix):
                base = c.name.removesuffix(suffix)
                pair = space.sides(base)
                if pair:
                    out[base] = tuple(a + space.index[p] for p in pair)
    return out


def load_layer(configs: Path, space: ControlSpace) -> ExpressionLayer:
    """Read configs/action_units.toml and configs/expressions.toml for ``space``."""
    aus = action_units.load(configs / "action_units.toml", space)
    if space.action_units and tuple(space.action_units) != aus.names:
        raise UserError(f"{configs}: action units of the control space differ from action_units.toml")
    rules = emotions.load(configs / "expressions.toml", targets(space, aus.names))
    for name, proto in zip(rules.names, rules.emfacs):
        for au in proto:
            if au not in aus.names:
                raise UserError(f"{configs / 'expressions.toml'}: [emotion.{name}] emfacs names {au!r}, "
                                f"which is not in action_units.toml")
    return ExpressionLayer(space, aus, rules)


@cache
def expression_layer(space: ControlSpace) -> ExpressionLayer:
    """The layer of the default configs for ``space`` (read once per space)."""
    return load_layer(resources.folder("configs"), space)
