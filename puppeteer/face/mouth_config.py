"""The numbers of the mouth (lip surface, Orbicularis Oris, jaw) from configs/face/mouth.toml.

Kept apart from the code that uses them so that a face can be tuned without touching it, and so
that a broken file is one clear line naming the file and the key rather than a traceback deep
inside a stage.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from puppeteer import configfile, resources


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
    opening: tuple[float, ...]
    thicken: float
    protrude: float
    evert: float              # radians
    skin_fade: tuple[float, ...]


@dataclass(frozen=True)
class StretchParams:
    slack: float              # share the mouth widens before the lips thin
    thin: float               # share of the red's height lost per unit of further widening
    most: float               # the largest share lost
    press: float              # the depth in front of the teeth shrinks by press times that share


@dataclass(frozen=True)
class MouthConfig:
    lips: LipParams
    jaw: JawParams
    oris: OrisParams
    stretch: StretchParams


KEYS = {"lips": ("grid", "reach", "gamma", "middle_density", "smoothing", "seam_weight"),
        "jaw": ("max_angle_deg", "glide", "corner_share", "cheek_band", "neck_band", "lip_reach"),
        "orbicularis_oris": ("narrow", "opening", "thicken", "protrude", "evert_deg", "skin_fade"),
        "lip_stretch": ("slack", "thin", "most", "press")}


def parse(doc: configfile.Document | dict, source: str = "mouth.toml") -> MouthConfig:
    """A MouthConfig from the parsed file; a ConfigError naming the file, table and key when wrong."""
    if isinstance(doc, dict):
        doc = configfile.Document(Path(source), "", doc, "mouth file")
    top = doc.root
    top.check_keys(KEYS, kind="table")
    lips, jaw, oris, stretch = (top.table(name) for name in KEYS)
    for table, name in ((lips, "lips"), (jaw, "jaw"), (oris, "orbicularis_oris"), (stretch, "lip_stretch")):
        table.check_keys(KEYS[name], required=KEYS[name])
    grid = lips.numbers("grid", 2, 4.0)
    if any(g != int(g) for g in grid):
        raise lips.error("grid", f"expected two whole numbers, got {lips.data['grid']!r}")
    lip = LipParams((int(grid[0]), int(grid[1])), lips.number("reach", 1.01, 5.0),
                    lips.number("gamma", 0.3, 3.0), lips.number("middle_density", 0.0, 0.95),
                    lips.number("smoothing", 0.0), lips.number("seam_weight", 0.0))
    jw = JawParams(math.radians(jaw.number("max_angle_deg", 0.0, 45.0)),
                   jaw.number("glide", 0.0, 3.0), jaw.number("corner_share", 0.0, 1.0),
                   jaw.number("cheek_band", 0.1), jaw.number("neck_band", 0.1), jaw.number("lip_reach", 1.0))
    fade = oris.numbers("skin_fade", 2, 0.0)
    if not fade[0] < fade[1]:
        raise oris.error("skin_fade", f"skin_fade must rise, got {oris.data['skin_fade']!r}")
    oo = OrisParams(oris.number("narrow", 0.2, 1.0), oris.numbers("opening", 2, 0.0),
                    oris.number("thicken", 0.5, 3.0), oris.number("protrude", 0.0, 3.0),
                    math.radians(oris.number("evert_deg", -60.0, 60.0)), fade)
    st = StretchParams(stretch.number("slack", 0.0, 1.0), stretch.number("thin", 0.0, 10.0),
                       stretch.number("most", 0.0, 0.9), stretch.number("press", 0.0, 1.0))
    return MouthConfig(lip, jw, oo, st)


def load(path: Path) -> MouthConfig:
    return parse(configfile.read(path, "mouth file"))


@cache
def default_config() -> MouthConfig:
    """configs/face/mouth.toml of the default rig."""
    return load(resources.config_path("face", "mouth.toml"))
