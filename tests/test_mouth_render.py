"""The open mouth as drawn: the cavity closes the opening (no backdrop, no hole through the
head), teeth show when the lips part and not through the rest parting, and the inside of the
mouth stays inside the head."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image, ImageDraw, ImageFilter

from puppeteer.face.head import head_params
from puppeteer.face.head.shape import HeadShape
from puppeteer.face.mouth_interior import MouthInterior
from puppeteer.face.rig import default_rig
from puppeteer.render.mouth_renderer import MIN_OPENING, MouthRenderer
from tests.headless import backdrop, foreground, to_image_xy

RIG = default_rig(0)
SIZE = (400, 400)


@pytest.fixture(scope="module")
def render_mesh():
    return RIG.mesh


def opening_mask(camera, vertices, rim) -> np.ndarray:
    """(H, W) bool: pixels inside the projected lip seam, two pixels in from its outline."""
    xy = to_image_xy(camera, vertices[rim], SIZE)
    outline = Image.new("L", SIZE, 0)
    ImageDraw.Draw(outline).polygon([tuple(p) for p in xy], fill=255)
    return np.asarray(outline.filter(ImageFilter.MinFilter(5))) > 0


@pytest.mark.parametrize("pose", [{"jaw_open": 0.5}, {"jaw_open": 1.0}, {"orbicularis_oris": 1.0, "jaw_open": 0.25},
                                  {"jaw_open": 0.3, "zygomatic_major_left": 0.8, "zygomatic_major_right": 0.8}])
@pytest.mark.parametrize("view", ["front", "three-quarter"])
def test_the_cavity_covers_the_opening(renderer, pose, view):
    vertices = RIG.solve(pose)
    image = renderer.render(vertices, RIG.normals(vertices), view=view, rigid=RIG.rigid(pose))
    camera = renderer.camera(view)
    inside = opening_mask(camera, vertices, renderer.scene.mouth.interior.rim)
    assert inside.sum() > 40, "the mouth must be open for this to test anything"
    mask = foreground(image, backdrop(renderer.ctx, SIZE))
    assert mask[inside].all()


def test_teeth_show_when_the_jaw_opens(renderer):
    def ivory(pose):
        vertices = RIG.solve(pose)
        image = np.asarray(renderer.render(vertices, RIG.normals(vertices), rigid=RIG.rigid(pose)), float)
        inside = opening_mask(renderer.camera("front"), vertices, renderer.scene.mouth.interior.rim)
        light = image.min(axis=2) > 150                      # bright and nearly grey: enamel
        return int((light & inside).sum()), int(inside.sum())
    teeth, area = ivory({"jaw_open": 0.5})
    assert teeth > 0.05 * area
    closed, _ = ivory({})
    assert closed == 0


def test_closed_lips_show_no_teeth(gl_ctx):
    mouth = MouthRenderer(gl_ctx, RIG.mesh)
    try:
        mouth.update(RIG.mesh.vertices, RIG.rigid({}))
        assert mouth.opening() < MIN_OPENING
        pose = {"jaw_open": 0.1}
        mouth.update(RIG.solve(pose), RIG.rigid(pose))
        assert mouth.opening() > MIN_OPENING
    finally:
        mouth.release()


def test_the_cavity_is_closed_and_attached_to_the_seam():
    interior = MouthInterior(RIG.mesh)
    points = interior.cavity(RIG.mesh.vertices, 0.2)
    np.testing.assert_array_equal(points[:len(interior.rim)], RIG.mesh.vertices[interior.rim])
    edges = np.sort(interior.triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    rim = set(range(len(interior.rim)))                   # the bag's first ring is the seam
    boundary = unique[counts == 1]
    assert np.all(counts <= 2)
    assert set(boundary.ravel().tolist()) == rim          # open only at the seam, where the lips are


def test_the_inside_of_the_mouth_stays_inside_the_head():
    interior = MouthInterior(RIG.mesh)
    shape = HeadShape(head_params())
    parts = [interior.upper_teeth, interior.lower_teeth, interior.upper_gums, interior.lower_gums,
             interior.tongue]
    for part in parts:
        assert shape.field(part.positions).max() < 0.0
    assert shape.field(interior.rings.reshape(-1, 3)).max() < 0.0
    assert len(interior.upper_teeth.triangles) and len(interior.lower_teeth.triangles)
