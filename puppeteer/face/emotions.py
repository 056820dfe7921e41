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

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from puppeteer import configfile
from puppeteer.errors import unknown_name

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


def _number(table: configfile.Table, key: str, low: float, high: float) -> float:
    value = table.raw(key)
    return float(configfile.check_number(value, low, high, None, lambda m: table.error(
        key, f"{key} {value!r} must be a number in [{low:g}, {high:g}]")))


def parse(data: configfile.Document | dict, targets: dict[str, tuple[int, ...]], source: str = "<memory>"
          ) -> EmotionRules:
    """Validate the parsed file; ``targets`` maps each valid rule name to its target indices."""
    doc = data if isinstance(data, configfile.Document) else configfile.Document(Path(source), "", data)
    top = doc.root
    if not isinstance(doc.data.get("emotion"), dict) or not doc.data["emotion"]:
        raise doc.error(("emotion",), "no [emotion.<name>] tables found")
    top.check_keys(("emotion",), kind="table")
    table = top.table("emotion")
    n_targets = 1 + max(i for idx in targets.values() for i in idx)
    rules: list[tuple[int, int, float, float, float]] = []
    suppress = np.zeros((len(table.data), n_targets))
    emfacs = []
    for e, (name, entry) in enumerate(table.tables()):
        entry.check_keys(KEYS)
        recruit = entry.raw("recruit", None)
        if not isinstance(recruit, dict) or not recruit:
            raise entry.error("recruit", "recruit must be a table of rules {target = {level, onset, full}}")
        for target, rule in entry.table("recruit").data.items():
            where = entry.table("recruit")
            if target not in targets:
                raise where.error(target, str(unknown_name("target", target, targets)))
            if not isinstance(rule, dict) or set(rule) != set(RULE_KEYS):
                raise where.error(target, "must be {level = .., onset = .., full = ..}")
            rule = where.table(target)
            level, onset, full = (_number(rule, k, 0.0, 1.0) for k in RULE_KEYS)
            if not onset < full:
                raise rule.error("onset", f"onset {onset:g} must be below full {full:g}")
            rules += [(e, t, level, onset, full) for t in targets[target]]
        against = entry.table("suppress", {})
        for target in against:
            if target not in targets:
                raise against.error(target, str(unknown_name("target", target, targets)))
            suppress[e, list(targets[target])] = _number(against, target, 0.0, 1.0)
        emfacs.append(tuple(entry.strings("emfacs", [])))
    cols = list(zip(*rules))
    return EmotionRules(tuple(table.data), tuple(emfacs), np.array(cols[0], dtype=np.intp),
                        np.array(cols[1], dtype=np.intp), np.array(cols[2]), np.array(cols[3]),
                        np.array(cols[4]), suppress, n_targets)


def load(path: Path, targets: dict[str, tuple[int, ...]]) -> EmotionRules:
    """Read and validate an expressions file."""
    return parse(configfile.read(path, "expressions file", "it needs [emotion.<name>] tables"), targets)
