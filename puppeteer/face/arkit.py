"""Apple ARKit's 52 face blendshapes from the face state, and back: ``configs/arkit.toml``.

Avatar apps (VSeeFace, Warudo, VNyan, VMagicMirror, three-vrm viewers), Unreal's Live Link and
Unity all read a face as ARKit's 52 weights in 0..1 ("perfect sync"). Each ``[shape.<name>]`` of
the table says which face controls show that shape, ``weight = clip(sum gain * level, 0, 1)``,
so the table is one matrix ``M`` (52 shapes x F *features*) applied to the control levels after
the expression layer. A feature is a control's level, or for a signed control (gaze) one of its
halves, ``max(level, 0)`` and ``max(-level, 0)`` (a negative gain in the file: ``gaze_x = -1.0``
reads the negative half).

Import (a Live Link Face CSV) runs the table backwards: the features the ``[import] leave``
list does not name are solved from the 52 weights by least squares (the pseudo-inverse of
their columns of ``M``), clipped to each control's range, and a signed control is its positive
half minus its negative half. Every shape with a control has at least one imported feature, and
shapes that share one feature (eyeSquintLeft and cheekSquintLeft both read the orbital
orbicularis oculi) agree for weights this module wrote, so export then import gives back the
same 52 weights; what the table folds together (a blink and both lids closing) comes back as one
of its spellings.

``ARKIT_SHAPES`` is ARKit's own list (``ARFaceAnchor.BlendShapeLocation``, in the order of
Apple's documentation); the file must name exactly those. Head pose is not a blendshape: it is
``head_pose`` (yaw, pitch, roll in radians), which VMC sends as the head bone and Live Link Face
writes as its HeadYaw/HeadPitch/HeadRoll columns.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from puppeteer import configfile, resources
from puppeteer.errors import unknown_name
from puppeteer.face.controls import ControlSpace, FaceState
from puppeteer.face.expressions import expression_layer

#: ARKit's 52 blendshape names, in the order of Apple's ARFaceAnchor.BlendShapeLocation docs
ARKIT_SHAPES = (
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft",
    "eyeSquintLeft", "eyeWideLeft",
    "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight", "eyeLookOutRight", "eyeLookUpRight",
    "eyeSquintRight", "eyeWideRight",
    "jawForward", "jawLeft", "jawRight", "jawOpen",
    "mouthClose", "mouthFunnel", "mouthPucker", "mouthLeft", "mouthRight",
    "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight",
    "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
    "mouthPressLeft", "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight",
    "mouthUpperUpLeft", "mouthUpperUpRight",
    "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
    "cheekPuff", "cheekSquintLeft", "cheekSquintRight",
    "noseSneerLeft", "noseSneerRight",
    "tongueOut",
)
HEAD_CONTROLS = ("head_yaw", "head_pitch", "head_roll")
SHAPE_KEYS = ("facs", "doc", "from")


@dataclass(frozen=True)
class Feature:
    """One column of the table: a control's level (sign +1) or its negative half (sign -1)."""

    control: int        # index in the control space
    sign: float

    def name(self, space: ControlSpace) -> str:
        return ("-" if self.sign < 0 else "") + space.controls[self.control].name


@dataclass(frozen=True)
class ArkitTable:
    """The table against one control space.

    Attributes:
        names: the 52 shape names (``ARKIT_SHAPES``).
        facs, docs: (52,) per shape, from the file.
        features: (F,) the columns of ``gains``.
        gains: (52, F) float64, weight of shape s = clip(gains[s] @ features, 0, 1).
        imported: (F,) bool, the features import solves for (not in ``[import] leave``).
        presets: the VRM 0.x preset names of ``[vrm.<Preset>]`` (Blink, A, I, U, E, O, Joy, ...).
        preset_gains: (P, 52), preset p = clip(preset_gains[p] @ weights, 0, 1).
    """

    space: ControlSpace
    names: tuple[str, ...]
    facs: tuple[str, ...]
    docs: tuple[str, ...]
    features: tuple[Feature, ...]
    gains: np.ndarray
    imported: np.ndarray
    presets: tuple[str, ...] = ()
    preset_gains: np.ndarray = field(default_factory=lambda: np.zeros((0, 52)))
    # derived once in __post_init__ (see there)
    _cols: np.ndarray = field(init=False, repr=False, compare=False)
    _signs: np.ndarray = field(init=False, repr=False, compare=False)
    _pos: np.ndarray = field(init=False, repr=False, compare=False)
    _neg: np.ndarray = field(init=False, repr=False, compare=False)
    _has_neg: bool = field(init=False, repr=False, compare=False)
    _pinv: np.ndarray = field(init=False, repr=False, compare=False)
    _head: np.ndarray = field(init=False, repr=False, compare=False)
    _low: np.ndarray = field(init=False, repr=False, compare=False)
    _high: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        cols = np.array([f.control for f in self.features], dtype=np.intp)
        signs = np.array([f.sign for f in self.features])
        n = len(self.space.controls)
        # the table as two (C, 52) matrices on a level's positive and negative halves: one
        # frame's weights are two small products (no gather), cheap enough for every frame
        pos, neg = np.zeros((n, len(self.names))), np.zeros((n, len(self.names)))
        for k, (c, sign) in enumerate(zip(cols, signs)):
            (pos if sign > 0 else neg)[c] += self.gains[:, k]
        pinv = np.linalg.pinv(self.gains[:, self.imported]) if self.imported.any() \
            else np.zeros((0, len(self.names)))
        head = np.array([self.space.index.get(n, -1) for n in HEAD_CONTROLS], dtype=np.intp)
        for name, value in (("_cols", cols), ("_signs", signs), ("_pos", pos), ("_neg", neg),
                            ("_has_neg", bool(neg.any())), ("_pinv", pinv), ("_head", head),
                            ("_low", np.array([c.low for c in self.space.controls])),
                            ("_high", np.array([c.high for c in self.space.controls]))):
            object.__setattr__(self, name, value)

    # -- face -> ARKit ----------------------------------------------------------------------
    def feature_values(self, levels: np.ndarray) -> np.ndarray:
        """(F,) or (N, F) features of (C,) or (N, C) control levels (space order)."""
        return np.maximum(levels[..., self._cols] * self._signs, 0.0)

    def weights_of_levels(self, levels: np.ndarray) -> np.ndarray:
        """(52,) or (N, 52) weights in 0..1 for resolved (C,) or (N, C) control levels."""
        levels = np.asarray(levels, dtype=np.float64)
        w = np.maximum(levels, 0.0) @ self._pos
        if self._has_neg:
            w += np.maximum(-levels, 0.0) @ self._neg
        np.maximum(w, 0.0, out=w)          # (np.clip costs several times these two on small arrays)
        return np.minimum(w, 1.0, out=w)

    def weights(self, state: FaceState) -> np.ndarray:
        """(52,) ARKit weights of a face state (expressions and AUs resolved first)."""
        if state.expressions or state.action_units:
            levels = self._layer(state.space).resolve(state)
        else:
            levels = state.levels
        if state.space is not self.space:
            levels = _reindex(levels, state.space, self.space)
        return self.weights_of_levels(levels)

    def preset_weights(self, weights: np.ndarray) -> np.ndarray:
        """(P,) VRM preset weights from (52,) ARKit weights."""
        w = self.preset_gains @ weights
        np.maximum(w, 0.0, out=w)
        return np.minimum(w, 1.0, out=w)

    def _layer(self, space: ControlSpace):
        """The expression layer of ``space``, kept for this table's own space: looking it up
        in the layer cache hashes the whole control space, a measurable part of a frame."""
        if space is not self.space:
            return expression_layer(space)
        layer = self.__dict__.get("_own_layer")
        if layer is None:
            layer = expression_layer(space)
            object.__setattr__(self, "_own_layer", layer)
        return layer

    def head_pose(self, levels: np.ndarray, head_range: float) -> tuple[float, ...] | np.ndarray:
        """(yaw, pitch, roll) or (N, 3) head yaw (+ subject's left), pitch (+ up), roll (+ top to the subject's
        left) in radians from the head controls (``head_range`` degrees at a level of 1)."""
        levels = np.asarray(levels, dtype=np.float64)
        if levels.ndim == 1:
            return tuple(math.radians(float(levels[i]) * head_range) if i >= 0 else 0.0 for i in self._head)
        out = np.zeros(levels.shape[:-1] + (3,))
        for k, i in enumerate(self._head):
            if i >= 0:
                out[..., k] = levels[..., i]
        return np.radians(out * head_range)

    # -- ARKit -> face ----------------------------------------------------------------------
    def levels_of_weights(self, weights: np.ndarray, base: np.ndarray | None = None) -> np.ndarray:
        """(C,) or (N, C) control levels that show (52,) or (N, 52) weights (see module doc).

        Controls the table does not import keep ``base`` (default: each control's rest).
        """
        w = np.clip(np.asarray(weights, dtype=np.float64), 0.0, 1.0)
        lead = w.shape[:-1]
        levels = np.broadcast_to(np.array([c.rest for c in self.space.controls]) if base is None else base,
                                 lead + (len(self.space.controls),)).copy()
        solved = np.maximum(w @ self._pinv.T, 0.0)       # (..., F_imported)
        cols, signs = self._cols[self.imported], self._signs[self.imported]
        written = np.unique(cols)
        levels[..., written] = 0.0
        for k in range(len(cols)):
            levels[..., cols[k]] += signs[k] * solved[..., k]
        levels[..., written] = np.clip(levels[..., written], self._low[written], self._high[written])
        return levels

    def imported_controls(self) -> list[str]:
        """The controls import writes, in space order."""
        return [self.space.controls[i].name for i in np.unique(self._cols[self.imported])]

    def for_rig(self, rig) -> ArkitTable:
        """The table for a rigged face: controls the rig does not drive show no shape (the eyes'
        gaze is drawn by the renderer, so it stays whatever the rig)."""
        driven = set(rig.controls) | {"gaze_x", "gaze_y"}
        keep = np.array([self.space.controls[f.control].name in driven for f in self.features])
        if keep.all():
            return self
        return ArkitTable(self.space, self.names, self.facs, self.docs, self.features,
                          self.gains * keep[None, :], self.imported & keep, self.presets, self.preset_gains)


def _reindex(levels: np.ndarray, src: ControlSpace, dst: ControlSpace) -> np.ndarray:
    out = np.array([c.rest for c in dst.controls])
    for i, c in enumerate(dst.controls):
        j = src.index.get(c.name)
        if j is not None:
            out[i] = levels[j]
    return out


def parse(doc: configfile.Document, space: ControlSpace) -> ArkitTable:
    """Validate ``configs/arkit.toml`` against ``space`` (a ConfigError naming shape and key)."""
    root = doc.root
    root.check_keys(("shape", "import", "vrm"), required=("shape",), kind="table")
    shapes = root.table("shape")
    names = tuple(shapes.keys())
    for name in names:
        if name not in ARKIT_SHAPES:
            raise shapes.error(name, str(unknown_name("ARKit shape", name, ARKIT_SHAPES)))
    missing = [n for n in ARKIT_SHAPES if n not in names]
    if missing:
        raise doc.error(("shape",), f"missing ARKit shapes: {', '.join(missing)} (all 52 are needed)")
    features: list[Feature] = []
    index: dict[Feature, int] = {}
    rows: list[dict[int, float]] = []
    facs, docs = [], []
    for name in ARKIT_SHAPES:
        entry = shapes.table(name)
        entry.check_keys(SHAPE_KEYS, required=("facs", "doc", "from"))
        facs.append(entry.string("facs"))
        docs.append(entry.string("doc"))
        sources = entry.raw("from")
        if not isinstance(sources, dict):
            raise entry.error("from", "from must be a table { control = gain, ... } (empty: always 0)")
        row: dict[int, float] = {}
        for control, gain in sources.items():
            where = entry.table("from")
            if control not in space.index:
                raise where.error(control, str(unknown_name("face control", control, space.names)))
            signed = space.controls[space.index[control]].low < 0
            configfile.check_number(gain, -1.0 if signed else 0.0, 1.0, None,
                                    lambda m, control=control, gain=gain, where=where, signed=signed: where.error(
                control, f"gain {gain!r} for {control} must be a number in "
                         + ("[-1, 1] (negative: its negative half)" if signed else "(0, 1] (its range starts at 0)")))
            if gain == 0:
                raise where.error(control, f"gain 0 for {control}: leave the control out instead")
            negative = gain < 0
            gain = abs(gain)
            feature = Feature(space.index[control], -1.0 if negative else 1.0)
            if feature not in index:
                index[feature] = len(features)
                features.append(feature)
            row[index[feature]] = float(gain)
        rows.append(row)
    gains = np.zeros((len(ARKIT_SHAPES), len(features)))
    for s, row in enumerate(rows):
        for f, g in row.items():
            gains[s, f] = g
    leave: set[int] = set()
    if "import" in root:
        imp = root.table("import")
        imp.check_keys(("leave",))
        for name in imp.strings("leave", []):
            sided = space.sides(name)
            if not sided:
                raise imp.error("leave", str(unknown_name("face control", name, space.names)))
            leave.update(space.index[s] for s in sided)
    imported = np.array([f.control not in leave for f in features], dtype=bool)
    for s, name in enumerate(ARKIT_SHAPES):
        if rows[s] and not any(imported[f] for f in rows[s]):
            raise doc.error(("shape", name, "from"),
                            f"every control of {name} is in [import] leave: import could not show it")
    presets, preset_gains = _presets(root)
    return ArkitTable(space, ARKIT_SHAPES, tuple(facs), tuple(docs), tuple(features), gains, imported,
                      presets, preset_gains)


def _presets(root) -> tuple[tuple[str, ...], np.ndarray]:
    """The [vrm.<Preset>] tables: {ARKit shape: gain} rows."""
    if "vrm" not in root:
        return (), np.zeros((0, len(ARKIT_SHAPES)))
    names, rows = [], []
    for name, entry in root.table("vrm").tables():
        entry.check_keys(("doc", "from"), required=("from",))
        entry.string("doc", "")
        sources = entry.raw("from")
        if not isinstance(sources, dict) or not sources:
            raise entry.error("from", "from must be a table { <ARKit shape> = gain, ... }")
        row = np.zeros(len(ARKIT_SHAPES))
        where = entry.table("from")
        for shape, gain in sources.items():
            if shape not in ARKIT_SHAPES:
                raise where.error(shape, str(unknown_name("ARKit shape", shape, ARKIT_SHAPES)))
            configfile.check_number(gain, 0.0, 1.0, 0.0, lambda m, shape=shape, gain=gain, where=where: where.error(
                shape, f"gain {gain!r} for {shape} must be a number in (0, 1]"))
            row[ARKIT_SHAPES.index(shape)] = gain
        names.append(name)
        rows.append(row)
    return tuple(names), np.array(rows)


def load(path: Path, space: ControlSpace) -> ArkitTable:
    """Read and validate an ARKit table file."""
    return parse(configfile.read(path, "ARKit table", "it needs [shape.<name>] tables"), space)


@cache
def _default(space: ControlSpace) -> ArkitTable:
    return load(resources.folder("configs") / "arkit.toml", space)


def arkit_table(space: ControlSpace, rig=None) -> ArkitTable:
    """The table of the shipped configs for ``space`` (read once per space), for ``rig`` if given."""
    table = _default(space)
    return table.for_rig(rig) if rig is not None else table


def arkit_weights(state: FaceState, rig=None) -> np.ndarray:
    """(52,) ARKit weights in ``ARKIT_SHAPES`` order for a face state (on ``rig``'s face if given)."""
    return arkit_table(state.space, rig).weights(state)


def radians_to_level(angle: float | np.ndarray, head_range: float) -> np.ndarray:
    """Head angle (radians) as a head control level (-1..1 for +-``head_range`` degrees)."""
    return np.clip(np.degrees(angle) / head_range, -1.0, 1.0)
