"""FACS action units as face controls: ``configs/action_units.toml`` read into one gain matrix.

An action unit (AU) is what FACS coders and face trackers (OpenFace) report, one number per
visible movement. Each ``[au.AUn]`` table says which controls show it and how strongly: at AU
intensity x (0..1) it asks control c for ``gain_c * x``. Several AUs may share a muscle (AU1 and
AU2 both pull on the middle frontalis); their requests combine by the fuzzy OR, the probabilistic
sum ``a + b - a b``, so co-occurring AUs add up but never past 1 and a single AU acts alone
exactly as written. A name without ``_right``/``_left`` means both sides.

Scales: intensities are 0..1 here. OpenFace's ``AUnn_r`` regressors and the FACS letter grades
A..E use 0..5 (A = 1 trace ... E = 5 maximum); ``from_openface`` divides by 5 and clips, the
simplest conversion that keeps E at full and trace at a fifth. Names are accepted as FACS writes
them ("AU12"), OpenFace's columns ("AU12_r", zero-padded "AU01_r") or a bare number ("12").
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from puppeteer.errors import UserError, unknown_name
from puppeteer.face.controls import ControlSpace

OPENFACE_MAX = 5.0
_NAME = re.compile(r"^(?:AU)?0*([0-9]+)([A-Z]?)(_R)?$")
KEYS = ("name", "controls", "doc")


def canonical(name: str) -> tuple[str, bool]:
    """("AUn", on_openface_scale) for "AU12", "au12", "AU01_r", "12"; unchanged if not AU-like."""
    m = _NAME.match(name.strip().upper())
    if not m:
        return name, False
    return f"AU{m.group(1)}{m.group(2)}", m.group(3) is not None


def from_openface(value: float) -> float:
    """OpenFace / FACS 0..5 intensity as 0..1: value / 5, clipped."""
    return float(min(1.0, max(0.0, value / OPENFACE_MAX)))


@dataclass(frozen=True)
class ActionUnits:
    """The AU table against one control space.

    Attributes:
        names: (A,) AU names in file order (``space.action_units`` order when read for a space).
        titles: (A,) FACS names ("lip corner puller").
        gains: (A, C) float64, the level each AU asks of each control at intensity 1.
    """

    names: tuple[str, ...]
    titles: tuple[str, ...]
    gains: np.ndarray

    def to_controls(self, intensities: np.ndarray) -> np.ndarray:
        """(C,) control levels for (A,) AU intensities in 0..1 (fuzzy OR over the AUs)."""
        x = np.clip(intensities, 0.0, 1.0)
        ask = np.clip(self.gains * x[:, None], 0.0, 1.0)
        return 1.0 - np.prod(1.0 - ask, axis=0)

    def controls_of(self, au: str, space: ControlSpace) -> dict[str, float]:
        """{control: gain} of one AU, for docs and tests."""
        row = self.gains[self.names.index(au)]
        return {space.controls[i].name: float(row[i]) for i in np.flatnonzero(row)}


def parse(data: dict, space: ControlSpace, source: str) -> ActionUnits:
    """Validate the parsed TOML against ``space`` (UserError naming file, AU and key)."""
    table = data.get("au") if isinstance(data, dict) else None
    if not isinstance(table, dict) or not table:
        raise UserError(f"{source}: no [au.<AUn>] tables found")
    gains = np.zeros((len(table), len(space.controls)))
    titles = []
    for row, (au, entry) in enumerate(table.items()):
        where = f"{source}: [au.{au}]"
        if canonical(au)[0] != au or not au.startswith("AU"):
            raise UserError(f"{where}: name must be written AU<number>, e.g. AU12")
        if not isinstance(entry, dict):
            raise UserError(f"{where}: must be a table")
        for key in entry:
            if key not in KEYS:
                raise UserError(f"{where}: unknown key {key!r}; valid: {', '.join(KEYS)}")
        controls = entry.get("controls")
        if not isinstance(controls, dict) or not controls:
            raise UserError(f"{where}: controls must be a table {{control = gain, ...}}")
        for name, gain in controls.items():
            targets = space.sides(name)
            if not targets:
                raise unknown_name(f"control in {where}", name, space.names)
            if isinstance(gain, bool) or not isinstance(gain, (int, float)) or not (
                    math.isfinite(gain) and 0.0 < gain <= 1.0):
                raise UserError(f"{where}: gain {gain!r} for {name} must be a number in (0, 1]")
            for target in targets:
                gains[row, space.index[target]] = gain
        titles.append(str(entry.get("name", "")))
    return ActionUnits(tuple(table), tuple(titles), gains)


def load(path: Path, space: ControlSpace) -> ActionUnits:
    """Read and validate an action-unit file."""
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise UserError(f"{path}: action-unit file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: {exc}") from None
    return parse(data, space, str(path))
