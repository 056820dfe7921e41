"""The numbers of the mouth (lip surface, Orbicularis Oris, jaw) from configs/face/mouth.toml.

Kept apart from the code that uses them so that a face can be tuned without touching it, and so
that a broken file is one clear line naming the file and the key rather than a traceback deep
inside a stage.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from puppeteer import resources
from puppeteer.errors import UserError


@dataclass(frozen=True)
class LipParams:
    grid: tuple[int, int]
    reach: float
    gamma: float
    middle_density: float
    smoothing: float
    seam_weight: float


@dataclass(frozen=True)
class JawParams:
    max_angle: float          # radians
    glide: float              # cm the jaw slides forward at max_angle
    corner_share: float
    cheek_band: float
    neck_band: float
    lip_reach: float


@dataclass(frozen=True)
class OrisParams:
    narrow: float
    opening: tuple[float, float]
    thicken: float
    protrude: float
    evert: float              # radians
    skin_fade: tuple[float, float]


@dataclass(frozen=True)
class MouthConfig:
    lips: LipParams
    jaw: JawParams
    oris: OrisParams


def _number(table: dict, key: str, where: str, low: float = -math.inf, high: float = math.inf) -> float:
    value = table.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise UserError(f"{where}: {key} must be a number, got {value!r}")
    if not low <= value <= high:
        raise UserError(f"{where}: {key} = {value} is outside [{low:g}, {high:g}]")
    return float(value)


def _pair(table: dict, key: str, where: str, low: float = 0.0) -> tuple[float, float]:
    value = table.get(key)
    if not isinstance(value, list) or len(value) != 2:
        raise UserError(f"{where}: {key} must be a list of two numbers, got {value!r}")
    return tuple(_number({key: v}, key, where, low) for v in value)  # type: ignore[return-value]


def parse(doc: dict, source: str = "mouth.toml") -> MouthConfig:
    """A MouthConfig from the parsed file; UserError naming the section and key when wrong."""
    try:
        lips, jaw, oris = doc["lips"], doc["jaw"], doc["orbicularis_oris"]
    except KeyError as exc:
        raise UserError(f"{source}: missing section [{exc.args[0]}]") from None
    w = f"{source} [lips]"
    grid = _pair(lips, "grid", w, 4)
    if any(g != int(g) for g in grid):
        raise UserError(f"{w}: grid must be two whole numbers, got {lips['grid']!r}")
    lip = LipParams((int(grid[0]), int(grid[1])), _number(lips, "reach", w, 1.01, 5.0),
                    _number(lips, "gamma", w, 0.3, 3.0), _number(lips, "middle_density", w, 0.0, 0.95),
                    _number(lips, "smoothing", w, 0.0),
                    _number(lips, "seam_weight", w, 0.0))
    w = f"{source} [jaw]"
    jw = JawParams(math.radians(_number(jaw, "max_angle_deg", w, 0.0, 45.0)),
                   _number(jaw, "glide", w, 0.0, 3.0), _number(jaw, "corner_share", w, 0.0, 1.0), _number(jaw, "cheek_band", w, 0.1),
                   _number(jaw, "neck_band", w, 0.1), _number(jaw, "lip_reach", w, 1.0))
    w = f"{source} [orbicularis_oris]"
    fade = _pair(oris, "skin_fade", w)
    if not fade[0] < fade[1]:
        raise UserError(f"{w}: skin_fade must rise, got {oris['skin_fade']!r}")
    oo = OrisParams(_number(oris, "narrow", w, 0.2, 1.0), _pair(oris, "opening", w),
                    _number(oris, "thicken", w, 0.5, 3.0), _number(oris, "protrude", w, 0.0, 3.0),
                    math.radians(_number(oris, "evert_deg", w, -60.0, 60.0)), fade)
    return MouthConfig(lip, jw, oo)


def load(path: Path) -> MouthConfig:
    try:
        with path.open("rb") as fh:
            doc = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: {exc}") from None
    return parse(doc, str(path))


@cache
def default_config() -> MouthConfig:
    """configs/face/mouth.toml of the default rig."""
    return load(resources.config_path("face", "mouth.toml"))
