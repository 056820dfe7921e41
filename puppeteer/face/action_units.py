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

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from puppeteer import configfile
from puppeteer.errors import unknown_name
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


def parse(data: configfile.Document | dict, space: ControlSpace, source: str = "<memory>") -> ActionUnits:
    """Validate the parsed file against ``space`` (a ConfigError naming file, AU and key)."""
    doc = data if isinstance(data, configfile.Document) else configfile.Document(Path(source), "", data)
    if not isinstance(doc.data.get("au"), dict) or not doc.data["au"]:
        raise doc.error(("au",), "no [au.<AUn>] tables found")
    doc.root.check_keys(("au",), kind="table")
    table = doc.root.table("au")
    gains = np.zeros((len(table.data), len(space.controls)))
    titles = []
    for row, au in enumerate(table.data):
        if canonical(au)[0] != au or not au.startswith("AU"):
            raise table.error(au, "name must be written AU<number>, e.g. AU12")
        entry = table.table(au)
        entry.check_keys(KEYS)
        controls = entry.raw("controls", None)
        if not isinstance(controls, dict) or not controls:
            raise entry.error("controls", "controls must be a table {control = gain, ...}")
        for name, gain in controls.items():
            targets = space.sides(name)
            if not targets:
                raise entry.table("controls").error(name, str(unknown_name("control", name, space.names)))
            configfile.check_number(gain, 0.0, 1.0, 0.0, lambda m: entry.table("controls").error(
                name, f"gain {gain!r} for {name} must be a number in (0, 1]"))
            for target in targets:
                gains[row, space.index[target]] = gain
        titles.append(entry.string("name", ""))
    return ActionUnits(tuple(table.data), tuple(titles), gains)


def load(path: Path, space: ControlSpace) -> ActionUnits:
    """Read and validate an action-unit file."""
    return parse(configfile.read(path, "action-unit file", "it needs [au.<AUn>] tables"), space)
