"""Emotion intensities to action units and controls: the rules of ``configs/expressions.toml``.

The paper converts emotion intensities to contraction levels with the fuzzy rules of Bui et al.
(2001); we keep their spirit in a small rule table that a person can read and tune:

- *recruit* rules: emotion e at intensity i asks target t (an AU of configs/action_units.toml or
  a face control) for ``level * s((i - onset) / (full - onset))``, s the smoothstep clipped to
  0..1. Staggered onsets make a mild emotion use few muscles and a full one all of them (mild
  anger only lowers the brows; full anger also glares, presses the lips and flares the nose).
- *suppress* rules: emotion e at intensity i scales what the *other* emotions ask of target t by
  ``1 - strength * i``: antagonists give way (a smile pushes the mouth corners' depressor aside),
  so a blend is not a sum of two faces.
- Several emotions asking for one target: the largest request wins (the fuzzy OR as maximum), so
  two emotions never drive a muscle past what either alone would.

Every step is continuous in the intensities, so a small change of input gives a small change of
face. docs/expressions.md lists the rules and why.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from puppeteer.errors import UserError, unknown_name

KEYS = ("doc", "emfacs", "recruit", "suppress")
RULE_KEYS = ("level", "onset", "full")


def smoothstep(t: np.ndarray) -> np.ndarray:
    """3t^2 - 2t^3 on t clipped to 0..1: starts and ends without a jolt."""
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


@dataclass(frozen=True)
class EmotionRules:
    """The rule table over T targets (the caller's order: AUs, then controls).

    Attributes:
        names: (E,) emotion names.
        emfacs: per emotion, its EMFACS prototype AUs (documentation and tests).
        emotion, target: (R,) which emotion and which target each recruit rule has.
        level, onset, full: (R,) the rule's constants.
        suppress: (E, T) strength with which each emotion suppresses the others at each target.
        n_targets: T.
    """

    names: tuple[str, ...]
    emfacs: tuple[tuple[str, ...], ...]
    emotion: np.ndarray
    target: np.ndarray
    level: np.ndarray
    onset: np.ndarray
    full: np.ndarray
    suppress: np.ndarray
    n_targets: int

    def evaluate(self, intensities: np.ndarray) -> np.ndarray:
        """(T,) requested levels for (E,) emotion intensities in 0..1."""
        i = np.clip(intensities, 0.0, 1.0)
        ask = self.level * smoothstep((i[self.emotion] - self.onset) / (self.full - self.onset))
        give = 1.0 - self.suppress[:, self.target] * i[:, None]                 # (E, R)
        give[self.emotion, np.arange(len(self.emotion))] = 1.0                  # not by itself
        ask = ask * np.prod(give, axis=0)
        out = np.zeros(self.n_targets)
        np.maximum.at(out, self.target, ask)
        return out


def _number(where: str, key: str, value, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or not low <= value <= high:
        raise UserError(f"{where}: {key} {value!r} must be a number in [{low:g}, {high:g}]")
    return float(value)


def parse(data: dict, targets: dict[str, tuple[int, ...]], source: str) -> EmotionRules:
    """Validate the parsed TOML; ``targets`` maps each valid rule name to its target indices."""
    table = data.get("emotion") if isinstance(data, dict) else None
    if not isinstance(table, dict) or not table:
        raise UserError(f"{source}: no [emotion.<name>] tables found")
    n_targets = 1 + max(i for idx in targets.values() for i in idx)
    rules: list[tuple[int, int, float, float, float]] = []
    suppress = np.zeros((len(table), n_targets))
    emfacs = []
    for e, (name, entry) in enumerate(table.items()):
        where = f"{source}: [emotion.{name}]"
        if not isinstance(entry, dict):
            raise UserError(f"{where}: must be a table")
        for key in entry:
            if key not in KEYS:
                raise UserError(f"{where}: unknown key {key!r}; valid: {', '.join(KEYS)}")
        recruit = entry.get("recruit")
        if not isinstance(recruit, dict) or not recruit:
            raise UserError(f"{where}: recruit must be a table of rules {{target = {{level, onset, full}}}}")
        for target, rule in recruit.items():
            if target not in targets:
                raise unknown_name(f"target in {where}.recruit", target, targets)
            if not isinstance(rule, dict) or set(rule) != set(RULE_KEYS):
                raise UserError(f"{where}.recruit.{target}: must be {{level = .., onset = .., full = ..}}")
            level = _number(f"{where}.recruit.{target}", "level", rule["level"], 0.0, 1.0)
            onset = _number(f"{where}.recruit.{target}", "onset", rule["onset"], 0.0, 1.0)
            full = _number(f"{where}.recruit.{target}", "full", rule["full"], 0.0, 1.0)
            if not onset < full:
                raise UserError(f"{where}.recruit.{target}: onset {onset:g} must be below full {full:g}")
            rules += [(e, t, level, onset, full) for t in targets[target]]
        for target, strength in (entry.get("suppress") or {}).items():
            if target not in targets:
                raise unknown_name(f"target in {where}.suppress", target, targets)
            suppress[e, list(targets[target])] = _number(f"{where}.suppress", target, strength, 0.0, 1.0)
        proto = entry.get("emfacs", [])
        if not isinstance(proto, list) or not all(isinstance(a, str) for a in proto):
            raise UserError(f"{where}: emfacs must be a list of AU names")
        emfacs.append(tuple(proto))
    cols = list(zip(*rules))
    return EmotionRules(tuple(table), tuple(emfacs), np.array(cols[0], dtype=np.intp),
                        np.array(cols[1], dtype=np.intp), np.array(cols[2]), np.array(cols[3]),
                        np.array(cols[4]), suppress, n_targets)


def load(path: Path, targets: dict[str, tuple[int, ...]]) -> EmotionRules:
    """Read and validate an expressions file."""
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise UserError(f"{path}: expressions file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: {exc}") from None
    return parse(data, targets, str(path))
