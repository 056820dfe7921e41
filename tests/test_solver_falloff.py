"""The Waters fall-off of one muscle: continuous everywhere, zero at v1, at Rf and at the cone's edge."""

from __future__ import annotations

import math

import numpy as np
import pytest

from puppeteer.face import reference
from puppeteer.face.mesh import FaceMesh, plain_tint
from puppeteer.face.muscles import muscles_from_dict
from puppeteer.face.rig import FaceRig
from puppeteer.face.waters import zone_distance

OMEGA, RS, RF, K, LEVEL = 40.0, 2.0, 5.0, 1.0, 0.5
MUSCLE = muscles_from_dict({"muscle": {"m": {
    "attachment": [0.0, 0.0, 0.0], "insertion": [0.0, 0.0, 2.0], "zone_angle": OMEGA, "rs": RS, "rf": RF,
    "k": K, "regions": ["right_lower_face"], "au": ["AU12"]}}})


def point_cloud(points) -> FaceMesh:
    points = np.asarray(points, dtype=np.float64)
    n = len(points)
    return FaceMesh(vertices=points, triangles=np.zeros((0, 3), np.int32), region=np.ones(n, np.int8),
                    subregions={}, tint=plain_tint(n))


def displacement(points):
    """Displacement of each point by the muscle at LEVEL in one step (the plain formula)."""
    mesh = point_cloud(points)
    return FaceRig(mesh, MUSCLE).solve([LEVEL], dc=1.0) - mesh.vertices


def at(distance, angle_deg=0.0, azimuth=0.3):
    a = math.radians(angle_deg)
    return [distance * math.sin(a) * math.cos(azimuth), distance * math.sin(a) * math.sin(azimuth),
            distance * math.cos(a)]


def size(points):
    return np.linalg.norm(displacement(points), axis=1)


def test_points_toward_the_attachment_and_never_more_than_ck():
    rng = np.random.default_rng(0)
    points = rng.uniform(-6, 6, (4000, 3))
    d = displacement(points)
    moving = np.linalg.norm(d, axis=1) > 0
    assert moving.sum() > 100
    toward = -points[moving] / np.linalg.norm(points[moving], axis=1, keepdims=True)
    along = np.einsum("ij,ij->i", d[moving], toward)
    np.testing.assert_allclose(along, np.linalg.norm(d[moving], axis=1), rtol=1e-5)
    assert np.linalg.norm(d, axis=1).max() <= LEVEL * K + 1e-6


def test_zero_at_the_attachment():
    s = size([[0.0, 0.0, 0.0], at(1e-4), at(1e-2)])
    assert s[0] == 0.0 and np.all(np.isfinite(s))
    assert s[1] < s[2] < 0.01 * LEVEL * K


def test_continuous_and_peaks_at_rs():
    eps = 1e-4
    below, peak, above = size([at(RS - eps), at(RS), at(RS + eps)])
    assert abs(below - above) < 1e-3
    assert peak == pytest.approx(LEVEL * K, abs=1e-6)
    along = size([at(d) for d in np.linspace(0.01, RF - 0.01, 200)])
    rising, falling = along[: np.argmax(along) + 1], along[np.argmax(along):]
    assert np.all(np.diff(rising) > 0) and np.all(np.diff(falling) < 0)
    assert np.abs(np.diff(along)).max() < 0.03   # no jumps anywhere along the axis


def test_fades_to_zero_at_rf():
    inside, edge, outside = size([at(RF - 1e-3), at(RF), at(RF + 1e-3)])
    assert outside == 0.0
    assert edge < 1e-6
    assert 0.0 < inside < LEVEL * K * (math.pi / 2) * 1e-3 / (RF - RS) * 1.01


def test_fades_to_zero_at_the_cone_edge():
    inside, edge, outside = size([at(RS, OMEGA - 1e-3), at(RS, OMEGA), at(RS, OMEGA + 1e-3)])
    assert outside == 0.0
    assert edge < 1e-5
    assert 0.0 < inside < 1e-3
    across = size([at(RS, a) for a in np.linspace(0.0, OMEGA + 5, 300)])
    assert np.abs(np.diff(across)).max() < 0.02  # continuous across the cone, no crease at its edge


def test_matches_the_reference_formula_on_a_grid():
    grid = np.stack(np.meshgrid(*[np.linspace(-5.5, 5.5, 13)] * 3), axis=-1).reshape(-1, 3)
    want = reference.solve(grid, np.ones(len(grid)), MUSCLE, [LEVEL], "parallel", dc=1.0) - grid
    np.testing.assert_allclose(displacement(grid), want, rtol=0, atol=1e-6)


def test_zone_distance_against_samples_of_the_zone():
    rng = np.random.default_rng(1)
    omega, rf = math.radians(OMEGA), RF
    n = 60000
    r = rf * rng.random(n) ** (1 / 3)
    cos_t = 1 - (1 - math.cos(omega)) * rng.random(n)
    phi = rng.uniform(0, 2 * np.pi, n)
    sin_t = np.sqrt(1 - cos_t ** 2)
    samples = np.column_stack([r * sin_t * np.cos(phi), r * sin_t * np.sin(phi), r * cos_t])
    points = rng.uniform(-9, 9, (200, 3))
    ones = np.ones(len(points))
    got = zone_distance(points, np.zeros((200, 3)), np.tile([0.0, 0.0, 1.0], (200, 1)), omega * ones, rf * ones)
    nearest = np.array([np.linalg.norm(samples - p, axis=1).min() for p in points])
    assert np.all(got <= nearest + 1e-9)           # never more than a point of the zone is away
    assert np.all(got >= nearest - 0.35)           # and close to the sampled nearest point
    inside = size(points) > 0
    assert np.all(got[inside] == 0.0)
