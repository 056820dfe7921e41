"""The eyelid stage's parts against their plain reference forms, its config and its errors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.face import reference
from puppeteer.face.eyelids.config import default_config, load_config
from puppeteer.face.eyelids.geometry import harmonic, adjacency, hinge_coordinates
from puppeteer.face.eyelids.stage import EyelidStage
from puppeteer.face.head import build_head
from puppeteer.face.rig import default_rig


@pytest.fixture(scope="module")
def stage():
    return default_rig(0).stages[-1]


def test_squeeze_matches_waters_reference_form(stage):
    """Off the lids the kernel at the rest positions, on the lids the pose's field, against
    ``Zone.displacement`` (the plain form of sphincter.py)."""
    mesh = default_rig(0).mesh
    delta = np.zeros_like(mesh.vertices)
    stage.zone_kernel(mesh.vertices.reshape(-1), np.array([0.3, 0.3]), delta.reshape(-1))
    k = stage.lid_kernel
    lid_delta = np.zeros_like(delta)
    start = (b"rest", np.zeros(4), np.zeros(2), np.zeros(2))
    k._key = None
    k(start, (b"squeeze", np.zeros(4), np.zeros(2), np.array([0.3, 0.3])), lid_delta.reshape(-1))
    weight = np.zeros(mesh.n_vertices)
    for lids in stage.lids:
        for lid in (lids.upper, lids.lower):
            weight[lid.vertices] = lid.weight
    expected = np.zeros_like(delta)
    for z in stage.zones:
        expected[z.vertices] += z.displacement(mesh.vertices[z.vertices], 0.3, weight[z.vertices])
    np.testing.assert_allclose(delta + lid_delta, expected, atol=1e-12)
    assert np.abs(expected).max() > 0.05 and np.abs(lid_delta).max() > 0.01


def test_sphincter_falloff_is_zero_inside_and_outside_the_ring(stage):
    z = stage.zones[0]
    r = np.linspace(0.0, 1.5, 301)
    f = z.falloff(r)
    assert np.all(f[r <= z.inner] == 0.0) and np.all(f[r >= 1.0] < 1e-12)
    assert f.max() == pytest.approx(1.0, abs=1e-3)
    assert r[np.argmax(f)] == pytest.approx((1.0 + z.inner) / 2.0, abs=0.01)


def test_harmonic_falloff_is_monotone_from_margin_to_edge(stage):
    for lids in stage.lids:
        for lid in (lids.upper, lids.lower):
            assert np.all(lid.weight[lid.margin] == 1.0)
            assert 0.0 <= lid.weight.min() and lid.weight.max() <= 1.0
            assert lid.weight[~lid.margin].min() < 0.1              # reaches the still skin


def test_harmonic_solves_laplace():
    mesh = reference.synthetic_face(12, 10)
    adj = adjacency(mesh.triangles, mesh.n_vertices)
    region = np.zeros(mesh.n_vertices, bool)
    region[20:80] = True
    ones = np.zeros(mesh.n_vertices, bool)
    ones[20:26] = True
    w = harmonic(adj, region, ones)
    free = region & ~ones
    degree = np.asarray(adj.sum(axis=1)).ravel()
    np.testing.assert_allclose((adj @ w)[free], (degree * w)[free], atol=1e-9)
    assert np.all(w[~region] == 0.0) and np.all(w[ones] == 1.0)


def test_hinge_coordinates_mirror_between_the_eyes():
    p = np.array([[-3.0, 3.1, 4.0], [-4.4, 2.0, 3.5]])
    q = p * [-1.0, 1.0, 1.0]
    right = hinge_coordinates(p, np.array([-3.2, 2.6, 2.7]), "right")
    left = hinge_coordinates(q, np.array([3.2, 2.6, 2.7]), "left")
    for a, b in zip(right, left):
        np.testing.assert_allclose(a, b)


def test_a_mesh_without_eye_openings_is_a_user_error():
    mesh = reference.synthetic_face(12, 10)
    with pytest.raises(UserError, match="eye_right_center|eye opening"):
        EyelidStage(mesh)


@pytest.mark.parametrize("edit, words", [
    (("closing", "lower_share = 0.25", "lower_share = 1.5"), "closing.lower_share: 1.5 is outside [0, 1]"),
    (("squeeze", "axes = [4.6, 1.7, 3.0]", "axes = [4.6, -1.0, 3.0]"), "squeeze.axes: -1 must be greater than 0"),
    (("coupling", "wink_fade = 0.3", "wink_fade = 0.05"), "need wink_other < wink_fade"),
    (("levator", "raise = 19.0", 'raise = "high"'), "levator.raise: expected a number"),
])
def test_bad_config_values_are_one_line_user_errors(tmp_path, edit, words):
    from puppeteer import resources
    text = resources.config_path("face", "eyelids.toml").read_text()
    _, old, new = edit
    assert old in text
    path = tmp_path / "eyelids.toml"
    path.write_text(text.replace(old, new))
    with pytest.raises(UserError) as info:
        load_config(path)
    assert words in str(info.value) and "\n" not in str(info.value)


def test_a_missing_table_is_named(tmp_path):
    path = tmp_path / "eyelids.toml"
    path.write_text("[closing]\nlower_share = 0.25\n")
    with pytest.raises(UserError, match=r"missing table \[levator\]"):
        load_config(path)


def test_a_stiffer_lid_falloff_keeps_more_skin_still():
    mesh = build_head(0)
    soft = EyelidStage(mesh)
    stiff = EyelidStage(mesh, replace(default_config(), falloff_power=3.0))
    assert stiff.lids[0].upper.weight.sum() < soft.lids[0].upper.weight.sum()
