"""Waters vector-muscle definitions (paper 3.1): read ``configs/face/muscles.toml`` into arrays.

A muscle is data, not code: attachment v1 (on the bone), insertion v2 (in the skin), zone half-angle
Omega, fall-off radii Rs < Rf, elasticity k (the largest displacement in cm at full contraction),
the region flags of the cut-off (paper 5) and the FACS action units it takes part in. The solver
works on whole arrays at once, so a file becomes one ``MuscleSet`` of (K, ...) arrays; every
mistake in the file is a one-line UserError naming the file, the muscle and the key, because the
file is written by hand.

Format, one table per muscle::

    [muscle.zygomatic_major_right]
    attachment = [x, y, z]     # v1, cm
    insertion = [x, y, z]      # v2, cm
    zone_angle = 35.0          # Omega, degrees, 0 < Omega <= 90
    rs = 2.5                   # fall-off start radius, cm from v1
    rf = 6.0                   # fall-off finish radius, cm from v1, > rs
    k = 0.9                    # cm at full contraction, >= 0
    regions = ["right_lower_face", "right_middle_face"]
    au = ["AU12"]
    doc = "pulls the mouth corner up and back"      # optional
    wrinkle_height = 0.05      # optional, cm (paper 4)
    wrinkle_count = 3          # optional, >= 1

Omega is limited to 90 degrees because the angular factor cos(alpha) turns negative beyond it
(the skin would be pushed away from the bone) and because the squared-cosine zone test of the
solver relies on cos(Omega) >= 0.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from puppeteer import configfile, resources
from puppeteer.errors import UserError, closest, unknown_name
from puppeteer.face.mesh import REGION_NUMBER, REGIONS

N_REGIONS = len(REGIONS)
REQUIRED = ("attachment", "insertion", "zone_angle", "rs", "rf", "k", "regions", "au")
OPTIONAL = ("doc", "wrinkle_height", "wrinkle_count")
MAX_WRINKLES = 100         # furrows along one muscle; far more than skin shows
_AU = re.compile(r"^AU[0-9]+[A-Z]?$")


@dataclass(frozen=True, eq=False)
class MuscleSet:
    """K vector muscles as arrays (row i is muscle ``names[i]``).

    Attributes:
        names: (K,) muscle names in file order (the order of every array below).
        v1: (K, 3) float64 attachments (bone end), cm.
        v2: (K, 3) float64 insertions (skin end), cm.
        omega: (K,) float64 zone half-angles, radians.
        rs: (K,) float64 fall-off start radii, cm.
        rf: (K,) float64 fall-off finish radii, cm.
        k: (K,) float64 elasticities, cm of displacement at full contraction.
        regions: (K, 11) bool, column r-1 set when the muscle may move region r.
        au: per muscle, the FACS action units it belongs to.
        doc: per muscle, what it does.
        wrinkle_height: (K,) float64 wrinkle amplitude in cm, 0 when none is given.
        wrinkle_count: (K,) int64 number of wrinkles, 0 when none is given.
        source: where the set came from (file path or a label), for messages.
    """

    names: tuple[str, ...]
    v1: np.ndarray
    v2: np.ndarray
    omega: np.ndarray
    rs: np.ndarray
    rf: np.ndarray
    k: np.ndarray
    regions: np.ndarray
    au: tuple[tuple[str, ...], ...]
    doc: tuple[str, ...]
    wrinkle_height: np.ndarray
    wrinkle_count: np.ndarray
    source: str = "<memory>"

    def __post_init__(self) -> None:
        for name in ("v1", "v2", "omega", "rs", "rf", "k", "regions", "wrinkle_height", "wrinkle_count"):
            getattr(self, name).setflags(write=False)

    def __len__(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise unknown_name("muscle", name, self.names) from None

    def region_names(self, i: int) -> list[str]:
        """Names of the regions muscle ``i`` may move."""
        return [REGIONS[int(r) + 1] for r in np.flatnonzero(self.regions[i])]

    def as_dicts(self) -> list[dict[str, Any]]:
        """One dict per muscle in the file's own vocabulary (degrees, region names)."""
        out = []
        for i, name in enumerate(self.names):
            entry: dict[str, Any] = {
                "name": name,
                "attachment": self.v1[i].tolist(),
                "insertion": self.v2[i].tolist(),
                "zone_angle": math.degrees(float(self.omega[i])),
                "rs": float(self.rs[i]),
                "rf": float(self.rf[i]),
                "k": float(self.k[i]),
                "regions": self.region_names(i),
                "au": list(self.au[i]),
                "doc": self.doc[i],
            }
            if self.wrinkle_count[i]:
                entry["wrinkle_height"] = float(self.wrinkle_height[i])
                entry["wrinkle_count"] = int(self.wrinkle_count[i])
            out.append(entry)
        return out


def _fail(source, muscle: str, message: str, key: str | None = None) -> UserError:
    """``source`` is a label (``FILE: muscle NAME: ...``) or the file's Document (with positions)."""
    if isinstance(source, configfile.Document):
        return source.error(("muscle", muscle) + ((key,) if key else ()), message)
    return UserError(f"{source}: muscle {muscle}: {message}")


def _number(source: configfile.Document | str, muscle: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _fail(source, muscle, f"{key} must be a finite number, got {value!r}", key)
    return float(value)


def _point(source: configfile.Document | str, muscle: str, key: str, value: Any) -> list[float]:
    if not isinstance(value, list) or len(value) != 3:
        raise _fail(source, muscle, f"{key} must be a list of three numbers [x, y, z] in cm, got {value!r}", key)
    return [_number(source, muscle, key, v) for v in value]


def _strings(source: configfile.Document | str, muscle: str, key: str, value: Any) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise _fail(source, muscle, f"{key} must be a list of strings, got {value!r}", key)
    return value


def _regions(source: configfile.Document | str, muscle: str, value: Any) -> np.ndarray:
    names = _strings(source, muscle, "regions", value)
    if not names:
        raise _fail(source, muscle, f"regions is empty; valid: {', '.join(REGIONS.values())}", "regions")
    flags = np.zeros(N_REGIONS, dtype=bool)
    for region in names:
        if region not in REGION_NUMBER:
            near = closest(region, REGION_NUMBER)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise _fail(source, muscle, f"unknown region {region!r} in regions{hint} valid: "
                                        f"{', '.join(REGIONS.values())}", "regions")
        flags[REGION_NUMBER[region] - 1] = True
    return flags


def _one(source: configfile.Document | str, name: str, entry: Any) -> dict[str, Any]:
    """Validate one muscle table and return its values in solver units."""
    if not isinstance(entry, dict):
        raise _fail(source, name, f"must be a table [muscle.{name}], got {entry!r}")
    for key in entry:
        if key not in REQUIRED and key not in OPTIONAL:
            near = closest(key, REQUIRED + OPTIONAL)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise _fail(source, name, f"unknown key {key!r}{hint} valid: {', '.join(REQUIRED + OPTIONAL)}", key)
    for key in REQUIRED:
        if key not in entry:
            raise _fail(source, name, f"missing key {key!r} (required: {', '.join(REQUIRED)})")
    v1 = _point(source, name, "attachment", entry["attachment"])
    v2 = _point(source, name, "insertion", entry["insertion"])
    if v1 == v2:
        raise _fail(source, name, f"attachment and insertion are the same point {v1}; the muscle needs a direction",
                    "insertion")
    zone = _number(source, name, "zone_angle", entry["zone_angle"])
    if not 0.0 < zone <= 90.0:
        raise _fail(source, name, f"zone_angle {zone:g} must be in (0, 90] degrees", "zone_angle")
    rs = _number(source, name, "rs", entry["rs"])
    rf = _number(source, name, "rf", entry["rf"])
    if rs <= 0.0:
        raise _fail(source, name, f"rs {rs:g} must be greater than 0", "rs")
    if rs >= rf:
        raise _fail(source, name, f"rs {rs:g} must be less than rf {rf:g}", "rs")
    k = _number(source, name, "k", entry["k"])
    if k < 0.0:
        raise _fail(source, name, f"k {k:g} must be 0 or more (cm at full contraction)", "k")
    aus = _strings(source, name, "au", entry["au"])
    for au in aus:
        if not _AU.match(au):
            raise _fail(source, name, f"au {au!r} is not a FACS action unit name like 'AU12'", "au")
    doc = entry.get("doc", "")
    if not isinstance(doc, str):
        raise _fail(source, name, f"doc must be a string, got {doc!r}", "doc")
    height = _number(source, name, "wrinkle_height", entry.get("wrinkle_height", 0.0))
    count = entry.get("wrinkle_count", 0)
    if "wrinkle_height" in entry or "wrinkle_count" in entry:
        if height < 0.0:
            raise _fail(source, name, f"wrinkle_height {height:g} must be 0 or more (cm)", "wrinkle_height")
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_WRINKLES:
            raise _fail(source, name, f"wrinkle_count must be a whole number from 1 to {MAX_WRINKLES}, "
                                      f"got {count!r}", "wrinkle_count")
    return {"v1": v1, "v2": v2, "omega": math.radians(zone), "rs": rs, "rf": rf, "k": k,
            "regions": _regions(source, name, entry["regions"]), "au": tuple(aus), "doc": doc,
            "wrinkle_height": height, "wrinkle_count": int(count)}


def muscles_from_dict(data: dict[str, Any], source: str = "<memory>", doc: configfile.Document | None = None
                      ) -> MuscleSet:
    """Build a MuscleSet from the parsed TOML (``{"muscle": {name: table}}``); with the file's
    ``doc``, errors carry the line and column of the key."""
    table = data.get("muscle") if isinstance(data, dict) else None
    if not isinstance(table, dict):
        if doc is not None:
            raise doc.error(("muscle",), "no [muscle.<name>] tables found")
        raise UserError(f"{source}: no [muscle.<name>] tables found")
    if doc is not None:
        doc.root.check_keys(("muscle",), kind="table")
    where = doc if doc is not None else source
    rows = [_one(where, name, entry) for name, entry in table.items()]
    col = lambda key, dtype=np.float64: np.array([r[key] for r in rows], dtype=dtype)  # noqa: E731
    k = len(rows)
    return MuscleSet(
        names=tuple(table),
        v1=col("v1").reshape(k, 3), v2=col("v2").reshape(k, 3),
        omega=col("omega"), rs=col("rs"), rf=col("rf"), k=col("k"),
        regions=np.array([r["regions"] for r in rows], dtype=bool).reshape(k, N_REGIONS),
        au=tuple(r["au"] for r in rows), doc=tuple(r["doc"] for r in rows),
        wrinkle_height=col("wrinkle_height"), wrinkle_count=col("wrinkle_count", np.int64),
        source=source,
    )


def load_muscles(path: Path | str) -> MuscleSet:
    """Read and validate a muscles TOML file."""
    doc = configfile.read(path, "muscle file", "it needs [muscle.<name>] tables")
    return muscles_from_dict(doc.data, str(doc.path), doc)


@cache
def default_muscles() -> MuscleSet:
    """The muscles of the default rig, ``configs/face/muscles.toml`` (read once)."""
    return load_muscles(resources.config_path("face", "muscles.toml"))
