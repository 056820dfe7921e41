"""A spec's design expanded into items: every combination, the listed items, or seeded samples.

Each item holds every factor and setting that decides its picture (defaults filled in), and its
id is a hash of exactly those: the same factors give the same id in any run, on any machine, in
any order, so a rerun recognises what is already written and two specs that share an item share
its id. Draws come from ``numpy.random.default_rng`` seeded by the spec's seed and the factor's
name (adding a factor leaves the others' draws alone); the Latin hypercube is scipy's
``stats.qmc.LatinHypercube``.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import zlib
from dataclasses import dataclass

import numpy as np

from puppeteer.batch import factors as known
from puppeteer.batch.spec import BatchSpec, Condition, Factor

DIGITS = 6          # drawn values are rounded to this many decimals: the value written is the value used


@dataclass(frozen=True)
class Item:
    """One image: its stable ``id``, every factor by name, and (for clips) its frame and ramp."""

    id: str
    factors: dict
    frame: int | None = None
    ramp: float = 1.0

    @property
    def file(self) -> str:
        """The image's path inside the output folder."""
        return f"images/{self.id}.png"


@dataclass(frozen=True)
class Plan:
    items: tuple[Item, ...]
    skipped: int            # combinations a [[skip]] rule left out
    repeated: int           # samples drawn twice (same factors, same id): rendered once


def item_id(factors: dict) -> str:
    """12 hex digits of the SHA-1 of the factors as sorted JSON (floats in shortest repr)."""
    text = json.dumps(factors, sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(text.encode()).hexdigest()[:12]


def expand(spec: BatchSpec) -> Plan:
    """Every item of ``spec`` in design order, skip rules applied, clips expanded into frames."""
    base = known.defaults()
    combos = {"grid": _grid, "list": _list, "random": _random}[spec.design](spec)
    items, seen, skipped, repeated = [], set(), 0, 0
    for combo in combos:
        factors = {**base, **combo}
        if any(all(_holds(c, factors.get(c.name)) for c in rule) for rule in spec.skips):
            skipped += 1
            continue
        frames = [(None, 1.0)] if spec.clip is None else list(enumerate(spec.clip.ramp()))
        key = item_id(factors)
        if key in seen:
            repeated += 1
            continue
        seen.add(key)
        for frame, ramp in frames:
            if frame is None:
                items.append(Item(key, factors))
            else:
                ramp = round(ramp, 12)
                items.append(Item(f"{key}-{frame:03d}", factors, frame, ramp))
    return Plan(tuple(items), skipped, repeated)


def _holds(condition: Condition, value) -> bool:
    if condition.test == "in":
        return value in condition.values
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return False
    bound = condition.values[0]
    return {"above": value > bound, "below": value < bound,
            "at_least": value >= bound, "at_most": value <= bound}[condition.test]


def _rng(spec: BatchSpec, name: str) -> np.random.Generator:
    return np.random.default_rng([spec.seed, zlib.crc32(name.encode())])


def _values(spec: BatchSpec, factor: Factor) -> tuple:
    if factor.uniform is None:
        return factor.values
    low, high = factor.uniform
    return tuple(round(float(v), DIGITS) for v in _rng(spec, factor.name).uniform(low, high, factor.draws))


def _grid(spec: BatchSpec):
    names = [f.name for f in spec.factors]
    for combo in itertools.product(*(_values(spec, f) for f in spec.factors)):
        yield dict(zip(names, combo))


def _list(spec: BatchSpec):
    shared = {f.name: _values(spec, f)[0] for f in spec.factors}
    for item in spec.items:
        yield {**shared, **item}


def _random(spec: BatchSpec):
    fixed = {f.name: f.values[0] for f in spec.factors if f.uniform is None and len(f.values) == 1}
    drawn = [f for f in spec.factors if f.name not in fixed]
    if spec.latin_hypercube and drawn:
        from scipy.stats import qmc
        u = qmc.LatinHypercube(d=len(drawn), rng=np.random.default_rng(spec.seed)).random(spec.samples)
    else:
        u = np.column_stack([_rng(spec, f.name).random(spec.samples) for f in drawn]) if drawn \
            else np.zeros((spec.samples, 0))
    for row in u:
        sample = dict(fixed)
        for f, x in zip(drawn, row):
            if f.uniform is not None:
                low, high = f.uniform
                sample[f.name] = round(float(low + x * (high - low)), DIGITS)
            else:
                sample[f.name] = f.values[min(int(x * len(f.values)), len(f.values) - 1)]
        yield sample
