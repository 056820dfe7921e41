"""Read ``configs/face/eyelids.toml``: the numbers of the lid model, checked once.

Every number is named in the file; a missing key or a value of the wrong kind is a one-line
UserError naming the file, the table and the key, because the file is written by hand.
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
class LidConfig:
    """The eyelid model's parameters (angles in radians here, lengths in cm)."""

    lower_share: float
    falloff_power: float
    levator_raise: float
    follow_upper_up: float
    follow_upper_down: float
    follow_lower_up: float
    follow_lower_down: float
    squeeze_upper: float
    squeeze_lower: float
    sphincter_centre: tuple[float, float]
    sphincter_axes: tuple[float, float, float]
    sphincter_inner: float
    sphincter_lid_share: float
    sphincter_k: float
    sphincter_bulge: float
    sphincter_reach: float
    wink_other: float
    wink_fade: float
    clearance: float


def _table(data: dict, name: str, path: Path) -> dict:
    table = data.get(name)
    if not isinstance(table, dict):
        raise UserError(f"{path}: missing table [{name}]")
    return table


def _number(table: dict, key: str, where: str, low: float = -math.inf, high: float = math.inf) -> float:
    value = table.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not low <= value <= high:
        raise UserError(f"{where}: {key} must be a number in [{low:g}, {high:g}], got {value!r}")
    return float(value)


def _numbers(table: dict, key: str, where: str, count: int = 2, positive: bool = False) -> tuple[float, ...]:
    value = table.get(key)
    ok = (isinstance(value, list) and len(value) == count
          and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value))
    if not ok or (positive and min(value) <= 0):
        kind = f"{count} {'positive ' if positive else ''}numbers"
        raise UserError(f"{where}: {key} must be {kind}, got {value!r}")
    return tuple(float(v) for v in value)


def load_config(path: Path | None = None) -> LidConfig:
    """Read and check an eyelids.toml (default: configs/face/eyelids.toml)."""
    path = resources.config_path("face", "eyelids.toml") if path is None else Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise UserError(f"{path}: {exc}") from None
    t = {name: _table(data, name, path) for name in ("closing", "levator", "follow", "squeeze", "coupling", "eyeball")}
    w = {name: f"{path} [{name}]" for name in t}
    deg = math.radians
    c, f, s, k = t["closing"], t["follow"], t["squeeze"], t["coupling"]
    cfg = LidConfig(
        lower_share=_number(c, "lower_share", w["closing"], 0.0, 1.0),
        falloff_power=_number(c, "falloff_power", w["closing"], 0.1, 10.0),
        levator_raise=deg(_number(t["levator"], "raise", w["levator"], 0.0, 45.0)),
        follow_upper_up=_number(f, "upper_up", w["follow"], 0.0, 1.0),
        follow_upper_down=_number(f, "upper_down", w["follow"], 0.0, 1.0),
        follow_lower_up=_number(f, "lower_up", w["follow"], 0.0, 1.0),
        follow_lower_down=_number(f, "lower_down", w["follow"], 0.0, 1.0),
        squeeze_upper=deg(_number(s, "upper", w["squeeze"], 0.0, 45.0)),
        squeeze_lower=deg(_number(s, "lower", w["squeeze"], 0.0, 45.0)),
        sphincter_centre=_numbers(s, "centre", w["squeeze"]),
        sphincter_axes=_numbers(s, "axes", w["squeeze"], count=3, positive=True),
        sphincter_inner=_number(s, "inner", w["squeeze"], 0.0, 0.95),
        sphincter_lid_share=_number(s, "lid_share", w["squeeze"], 0.0, 1.0),
        sphincter_k=_number(s, "k", w["squeeze"], 0.0, 3.0),
        sphincter_bulge=_number(s, "bulge", w["squeeze"], 0.0, 1.0),
        sphincter_reach=_number(s, "reach", w["squeeze"], 0.0, 5.0),
        wink_other=_number(k, "wink_other", w["coupling"], 0.0, 1.0),
        wink_fade=_number(k, "wink_fade", w["coupling"], 0.0, 1.0),
        clearance=_number(t["eyeball"], "clearance", w["eyeball"], 0.0, 1.0),
    )
    if not cfg.wink_other < cfg.wink_fade:
        raise UserError(f"{w['coupling']}: need wink_other < wink_fade, got {cfg.wink_other:g} and {cfg.wink_fade:g}")
    return cfg


@cache
def default_config() -> LidConfig:
    return load_config()
