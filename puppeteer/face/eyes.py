"""Eyeballs and gaze (paper 2.3): where each eye points, limited to its socket's range.

Each eye turns about its centre (the mesh landmarks ``eye_right_center`` and ``eye_left_center``)
by a yaw about the vertical axis, positive towards the subject's left (+x), and then a pitch,
positive up (Fick angles: the gaze direction is (sin yaw cos pitch, sin pitch, cos yaw cos
pitch), the rest gaze +z). What an eye can reach is an ellipse in the (yaw, pitch) plane whose
half-axes come from ``configs/face/eyes.toml`` (yaw to either side, and separate up and down
half-axes). A direction outside it is pulled back along the ray from the origin of that plane
onto the ellipse's edge, so the eye keeps the direction's angle and never passes the edge.

Two ways to aim, both independent of the muscles:
- ``gaze_rotations(gaze_x, gaze_y)``: the performer's controls in [-1, 1]^2, both eyes parallel
  (a target at infinity). The square is mapped onto the ellipse with the elliptical grid mapping
  (u = x sqrt(1 - y^2/2), v = y sqrt(1 - x^2/2)), which keeps the axes exact (gaze_x = 1 is the
  full yaw) and sends the square's corners to the ellipse edge, with no dead zone.
- ``look_at(point)``: each eye aims at a 3D point from its own centre, so the eyes converge on
  near targets (Parke's eye tracking).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from puppeteer import configfile, resources
from puppeteer.errors import UserError, unknown_name

SIDES = ("right", "left")


@dataclass(frozen=True)
class RotationRange:
    """The elliptical range of one eye, half-axes in degrees."""

    yaw: float
    up: float
    down: float

    def pitch_axis(self, pitch: float) -> float:
        return self.up if pitch >= 0.0 else self.down

    def extent(self, yaw: float, pitch: float) -> float:
        """Elliptical norm: 1 on the edge, below 1 inside, above 1 outside."""
        return math.hypot(yaw / self.yaw, pitch / self.pitch_axis(pitch))

    def clamp(self, yaw: float, pitch: float) -> tuple[float, float]:
        """The direction itself if inside, else its radial projection onto the edge."""
        s = self.extent(yaw, pitch)
        if s <= 1.0:
            return yaw, pitch
        return yaw / s, pitch / s


@dataclass(frozen=True)
class EyeRotation:
    """One eye's rotation from rest: yaw (+ towards +x, the subject's left), pitch (+ up)."""

    yaw: float = 0.0
    pitch: float = 0.0

    @property
    def direction(self) -> np.ndarray:
        """(3,) unit gaze direction in head coordinates."""
        y, p = math.radians(self.yaw), math.radians(self.pitch)
        return np.array([math.sin(y) * math.cos(p), math.sin(p), math.cos(y) * math.cos(p)])

    @property
    def matrix(self) -> np.ndarray:
        """(3, 3) rotation R_y(yaw) @ R_x(-pitch): takes the rest gaze +z to ``direction``."""
        y, p = math.radians(self.yaw), math.radians(self.pitch)
        cy, sy, cp, sp = math.cos(y), math.sin(y), math.cos(p), math.sin(p)
        ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
        rx = np.array([[1.0, 0.0, 0.0], [0.0, cp, sp], [0.0, -sp, cp]])
        return ry @ rx


@dataclass(frozen=True)
class GazePose:
    """The rotations of both eyes for one frame."""

    right: EyeRotation = EyeRotation()
    left: EyeRotation = EyeRotation()

    def __getitem__(self, side: str) -> EyeRotation:
        if side not in SIDES:
            raise unknown_name("eye", side, SIDES)
        return self.right if side == "right" else self.left


@dataclass(frozen=True)
class IrisColour:
    """sRGB colours of an iris: near the pupil, towards the edge, and the limbal ring."""

    pupil_side: tuple[float, ...]     # three each (the reader checks the count)
    outer: tuple[float, ...]
    limbus: tuple[float, ...]


@dataclass(frozen=True)
class EyeConfig:
    """Sizes, ranges and iris colours from configs/face/eyes.toml."""

    radius: float
    iris_radius: float
    pupil_radius: float
    ranges: dict[str, RotationRange]
    irises: dict[str, IrisColour]
    default_iris: str

    def iris(self, name: str | None = None) -> IrisColour:
        """The named iris colour (default from the config); UserError naming the choices."""
        name = self.default_iris if name is None else name
        if name not in self.irises:
            raise unknown_name("iris colour", name, self.irises)
        return self.irises[name]


SIZES = ("radius", "iris_radius", "pupil_radius")
AXES = ("yaw", "up", "down")
IRIS = ("pupil_side", "outer", "limbus")


def load_config(path: Path | None = None) -> EyeConfig:
    """Read and check an eyes.toml (default: configs/face/eyes.toml)."""
    path = resources.config_path("face", "eyes.toml") if path is None else Path(path)
    doc = configfile.read(path, "eyes file")
    top = doc.root
    top.check_keys(("eyeball", "range", "iris"), required=("eyeball", "range", "iris"))
    ball = top.table("eyeball")
    ball.check_keys(SIZES, required=SIZES)
    sizes = {k: ball.number(k, above=0.0) for k in SIZES}
    if not sizes["pupil_radius"] < sizes["iris_radius"] < sizes["radius"]:
        raise ball.error(None, f"need pupil_radius < iris_radius < radius, got {sizes}")
    base = top.table("range")
    base.check_keys(AXES + SIDES)
    ranges = {}
    for side in SIDES:
        own = base.table(side, {})
        own.check_keys(AXES)
        axes = []
        for k in AXES:
            table = own if k in own else base
            axes.append(table.number(k, high=90.0, above=0.0))
            if axes[-1] >= 90.0:
                raise table.error(k, f"half-axes must be below 90 degrees, got {axes[-1]:g}")
        ranges[side] = RotationRange(*axes)
    iris = top.table("iris")
    iris.check_keys(("default", "colours"), required=("colours",))
    irises = {}
    for name, colour in iris.table("colours").tables():
        colour.check_keys(IRIS, required=IRIS)
        irises[name] = IrisColour(*(colour.numbers(k, 3, 0.0, 1.0) for k in IRIS))
    if not irises:
        raise iris.error("colours", "no [iris.colours.<name>] tables")
    default = iris.string("default", next(iter(irises)), choices=irises, kind="default iris colour")
    return EyeConfig(ranges=ranges, irises=irises, default_iris=default, **sizes)


@cache
def default_config() -> EyeConfig:
    return load_config()


@dataclass(frozen=True)
class Eye:
    """One eyeball: its side, centre (cm, head coordinates) and rotation range."""

    side: str
    centre: np.ndarray
    range: RotationRange

    def aim(self, direction: np.ndarray) -> EyeRotation:
        """The rotation that points this eye along ``direction``, clamped to its range."""
        d = np.asarray(direction, dtype=np.float64)
        if not np.all(np.isfinite(d)) or not np.any(d):
            return EyeRotation()
        yaw = math.degrees(math.atan2(d[0], d[2]))
        pitch = math.degrees(math.atan2(d[1], math.hypot(d[0], d[2])))
        return EyeRotation(*self.range.clamp(yaw, pitch))


class EyeModel:
    """Both eyes of a head: sizes from the config, centres from the mesh's landmarks."""

    def __init__(self, right_centre, left_centre, config: EyeConfig | None = None) -> None:
        self.config = config or default_config()
        centres = {"right": right_centre, "left": left_centre}
        self.eyes = {side: Eye(side, np.asarray(centres[side], dtype=np.float64).reshape(3),
                               self.config.ranges[side]) for side in SIDES}

    @classmethod
    def from_mesh(cls, mesh, config: EyeConfig | None = None) -> "EyeModel":
        """Eyes placed at ``mesh.landmarks["eye_right_center"]`` and ``["eye_left_center"]``."""
        missing = [f"eye_{s}_center" for s in SIDES if f"eye_{s}_center" not in mesh.landmarks]
        if missing:
            raise UserError(f"mesh has no landmark {', '.join(missing)}; eyes need both eye centres "
                            f"(landmarks present: {', '.join(sorted(mesh.landmarks)) or 'none'})")
        return cls(mesh.landmarks["eye_right_center"], mesh.landmarks["eye_left_center"], config)

    @property
    def radius(self) -> float:
        return self.config.radius

    def gaze_rotations(self, gaze_x: float, gaze_y: float) -> GazePose:
        """Both eyes parallel, from controls in [-1, 1] (outside values are clipped, NaN is 0)."""
        x, y = (float(np.clip(np.nan_to_num(v), -1.0, 1.0)) for v in (gaze_x, gaze_y))
        u = x * math.sqrt(max(0.0, 1.0 - y * y / 2.0))
        v = y * math.sqrt(max(0.0, 1.0 - x * x / 2.0))
        rotations = {}
        for side, eye in self.eyes.items():
            r = eye.range
            rotations[side] = EyeRotation(*r.clamp(u * r.yaw, v * r.pitch_axis(v)))
        return GazePose(**rotations)

    def look_at(self, target) -> GazePose:
        """Each eye aimed from its centre at the 3D point ``target`` (cm), clamped to its range."""
        t = np.asarray(target, dtype=np.float64).reshape(3)
        return GazePose(**{side: eye.aim(t - eye.centre) for side, eye in self.eyes.items()})

    def pose(self, gaze_x: float = 0.0, gaze_y: float = 0.0, target=None) -> GazePose:
        """``look_at(target)`` when a target is given, else ``gaze_rotations(gaze_x, gaze_y)``."""
        return self.gaze_rotations(gaze_x, gaze_y) if target is None else self.look_at(target)
