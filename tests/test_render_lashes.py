"""Eyelashes and brow hair on the default head: lashes stand off the lid margins and follow the
lids; the brows are drawn as strands, the lash lines stay plain (render/lashes.py,
shaders/brow_hair.glsl)."""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.face.controls import FaceState
from puppeteer.face.rig import default_rig
from puppeteer.pipeline.headless import HeadlessFace
from puppeteer.render.camera import Camera
from puppeteer.render.face_renderer import brow_strands
from puppeteer.render.lashes import Lid, _margins


@pytest.fixture(scope="module")
def rig():
    return default_rig(0)


def _lids(rig):
    return [(Lid(rig.mesh, margin, upper), side) for margin, upper, side in _margins(rig.mesh)]


def _posed(rig, **levels):
    state = FaceState()
    for name, value in levels.items():
        state.set(name, value)
    posed = rig.frame(rig.levels(state))
    return posed.vertices, posed.normals


def test_four_lids_from_the_inner_canthus_to_the_outer(rig):
    lids = _lids(rig)
    assert sorted((lid.upper, side) for lid, side in lids) == [(False, -1.0), (False, 1.0), (True, -1.0), (True, 1.0)]
    for lid, side in lids:
        xs = rig.mesh.vertices[lid.margin, 0] * side
        assert xs[-1] - xs[0] > 2.0                       # runs outwards across the eye
        assert lid.length.max() == pytest.approx(0.7 if lid.upper else 0.3, rel=0.05)
        assert lid.length[0] < 0.5 * lid.length.max() and lid.length[-1] < 0.6 * lid.length.max()


def test_lashes_curl_away_from_the_eye_and_ride_on_the_lids(rig):
    rest, rest_n = _posed(rig)
    closed, closed_n = _posed(rig, blink=1.0)
    for lid, _ in _lids(rig):
        root, _, tip = lid.points(rest, rest_n)
        longest = np.argmax(lid.length)
        up = tip[longest, 1] - root[longest, 1]
        assert (up > 0.2) if lid.upper else (up < -0.05)              # upper up, lower down
        out = (tip[longest] - root[longest]) @ rest_n[lid.margin[longest]]
        assert out > 0.3 * lid.length[longest]                        # out of the skin
        assert np.allclose(root, rest[lid.margin])                    # rooted on the margin
        moved = lid.points(closed, closed_n)[0]
        if lid.upper:                                                 # the blink carries them down
            assert moved[longest, 1] < root[longest, 1] - 0.4


def test_the_lash_lines_are_kept_out_of_the_brow_strands(rig):
    mesh = rig.mesh
    weight = brow_strands(mesh.vertices, mesh.landmarks)
    brows = mesh.subregions["eyebrows"]
    assert weight[brows].min() == 1.0
    margins = np.concatenate([margin for margin, _, _ in _margins(mesh)])
    assert weight[margins].max() == 0.0
    assert np.all(brow_strands(mesh.vertices, {}) == 1.0)            # no eyes: no lash lines


def _eyes_camera(rig, aspect: float) -> Camera:
    lm = rig.mesh.landmarks
    pts = np.array([lm[f"{part}_{s}_{k}"] for s in ("right", "left") for part, ks in
                    (("eye", ("inner", "outer", "top", "bottom")), ("brow", ("inner", "outer"))) for k in ks])
    lo, hi = pts.min(axis=0) - [0.4, 0.4, 0.0], pts.max(axis=0) + [0.4, 0.3, 0.0]
    return Camera(target=(lo + hi) / 2.0, fov_y=14.0, aspect=aspect, radius=15.0).framed(np.array([lo, hi]), margin=1.05)


def test_lashes_and_strands_are_drawn_over_the_face(rig):
    size = (320, 150)
    with HeadlessFace(rig, size) as face:
        camera = _eyes_camera(rig, size[0] / size[1])
        with_lashes = np.asarray(face.image(FaceState(), camera), dtype=int)
        scene = face.drawer.scene
        lashes, scene.lashes = scene.lashes, None
        try:
            bare = np.asarray(face.image(FaceState(), camera), dtype=int)
        finally:
            scene.lashes = lashes
    darker = (bare - with_lashes).sum(axis=2) > 60
    assert darker.sum() > 150                                          # dark strands round the eyes
    # the brows: strands make the band uneven along it, where one flat colour would not be
    brow_rows = with_lashes[: size[1] // 3, :, :].sum(axis=2)
    dark = brow_rows < np.percentile(brow_rows, 20)
    assert 0.05 < dark.mean() < 0.5
