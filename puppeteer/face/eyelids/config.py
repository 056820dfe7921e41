"""Read ``configs/face/eyelids.toml``: the numbers of the lid model, checked once.

Every number is named in the file; a missing key or a value of the wrong kind is a one-line
UserError naming the file, the table and the key, because the file is written by hand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from puppeteer import configfile, resources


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
    sphincter_centre: tuple[float, ...]     # the reader checks the count (2)
    sphincter_axes: tuple[float, ...]       # (3)
    sphincter_inner: float
    sphincter_lid_share: float
    sphincter_k: float
    sphincter_bulge: float
    sphincter_reach: float
    wink_other: float
    wink_fade: float
    clearance: float


KEYS = {"closing": ("lower_share", "falloff_power"), "levator": ("raise",),
        "follow": ("upper_up", "upper_down", "lower_up", "lower_down"),
        "squeeze": ("upper", "lower", "centre", "axes", "inner", "k", "bulge", "lid_share", "reach"),
        "coupling": ("wink_other", "wink_fade"), "eyeball": ("clearance",)}


def load_config(path: Path | None = None) -> LidConfig:
    """Read and check an eyelids.toml (default: configs/face/eyelids.toml)."""
    path = resources.config_path("face", "eyelids.toml") if path is None else Path(path)
    top = configfile.read(path, "eyelids file").root
    top.check_keys(KEYS, kind="table")
    t = {name: top.table(name) for name in KEYS}
    for name, keys in KEYS.items():
        t[name].check_keys(keys, required=keys)
    deg = math.radians
    c, f, s, k = t["closing"], t["follow"], t["squeeze"], t["coupling"]
    cfg = LidConfig(
        lower_share=c.number("lower_share", 0.0, 1.0),
        falloff_power=c.number("falloff_power", 0.1, 10.0),
        levator_raise=deg(t["levator"].number("raise", 0.0, 45.0)),
        follow_upper_up=f.number("upper_up", 0.0, 1.0),
        follow_upper_down=f.number("upper_down", 0.0, 1.0),
        follow_lower_up=f.number("lower_up", 0.0, 1.0),
        follow_lower_down=f.number("lower_down", 0.0, 1.0),
        squeeze_upper=deg(s.number("upper", 0.0, 45.0)),
        squeeze_lower=deg(s.number("lower", 0.0, 45.0)),
        sphincter_centre=s.numbers("centre", 2),
        sphincter_axes=s.numbers("axes", 3, above=0.0),
        sphincter_inner=s.number("inner", 0.0, 0.95),
        sphincter_lid_share=s.number("lid_share", 0.0, 1.0),
        sphincter_k=s.number("k", 0.0, 3.0),
        sphincter_bulge=s.number("bulge", 0.0, 1.0),
        sphincter_reach=s.number("reach", 0.0, 5.0),
        wink_other=k.number("wink_other", 0.0, 1.0),
        wink_fade=k.number("wink_fade", 0.0, 1.0),
        clearance=t["eyeball"].number("clearance", 0.0, 1.0),
    )
    if not cfg.wink_other < cfg.wink_fade:
        raise k.error("wink_fade", f"need wink_other < wink_fade, got {cfg.wink_other:g} and {cfg.wink_fade:g}")
    return cfg


@cache
def default_config() -> LidConfig:
    return load_config()
