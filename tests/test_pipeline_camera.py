"""The live camera gives the renderer camera's matrices, recomputed exactly when it moves."""

import numpy as np

from puppeteer.pipeline.camera import LiveCamera
from puppeteer.render.camera import Camera


def same(a: Camera, b: Camera) -> bool:
    return (np.array_equal(a.view_projection(), b.view_projection())
            and all(np.array_equal(x, y) for x, y in zip(a.axes(), b.axes())))


def test_matches_the_plain_camera_through_moves(egg):
    live = LiveCamera.preset("three-quarter", egg.vertices, aspect=1.5)
    plain = Camera.preset("three-quarter", egg.vertices, aspect=1.5)
    assert isinstance(live, LiveCamera) and same(live, plain)
    first = live.view_projection()
    assert live.view_projection() is first                     # cached while unmoved
    for cam in (live, plain):
        cam.orbit(12.0, -5.0)
        cam.zoom(1.3)
        cam.aspect = 2.0
    assert same(live, plain) and live.view_projection() is not first
    live.target = live.target + 1.0
    plain.target = plain.target + 1.0
    assert same(live, plain)
    assert np.allclose(live.project(egg.vertices[:5], (300, 150)), plain.project(egg.vertices[:5], (300, 150)))
