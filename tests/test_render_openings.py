"""Back faces only through the openings: the loops, their rectangles, and the same picture."""

from __future__ import annotations

import moderngl
import numpy as np
import pytest

from puppeteer.render.camera import gl
from puppeteer.render.frame import FrameRenderer
from puppeteer.render.openings import boundary_loops, intersect, merge_rects, opening_rects
from puppeteer.render.programs import set_uniforms
from puppeteer.render.scene import FaceScene

CUBE_V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
CUBE_QUADS = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]


def cube(skip=()):
    tris = []
    for i, (a, b, c, d) in enumerate(CUBE_QUADS):
        if i not in skip:
            tris += [(a, b, c), (a, c, d)]
    return np.array(tris)


def test_closed_mesh_has_no_openings():
    assert boundary_loops(cube()) == []


def test_each_hole_is_one_loop():
    loops = boundary_loops(cube(skip=(0,)))
    assert [sorted(lp.tolist()) for lp in loops] == [[0, 1, 2, 3]]
    two = boundary_loops(cube(skip=(0, 1)))
    assert sorted(sorted(lp.tolist()) for lp in two) == [[0, 1, 2, 3], [4, 5, 6, 7]]


def test_egg_head_has_eye_and_mouth_openings(egg):
    loops = boundary_loops(egg.triangles, egg.n_vertices)
    centres = sorted((egg.vertices[lp].mean(axis=0) for lp in loops), key=lambda c: c[1])
    assert len(loops) == 3
    assert centres[0][1] < 0 < centres[1][1] and centres[2][1] > 0   # mouth below, eyes above
    assert centres[1][0] * centres[2][0] < 0                          # one eye on each side


def test_rectangles_hold_the_projected_loops(egg):
    from puppeteer.render.camera import Camera
    cam = Camera.preset("three-quarter", egg.vertices, aspect=1.5)
    loops = boundary_loops(egg.triangles, egg.n_vertices)
    size = (300, 200)
    rects = opening_rects(cam, egg.vertices, loops, size)
    for loop in loops:
        p = cam.project(egg.vertices[loop], size)[:, :2]
        if (p < 0).any() or (p > size).any():
            continue
        assert any(x <= p[:, 0].min() and p[:, 0].max() <= x + w and y <= p[:, 1].min()
                   and p[:, 1].max() <= y + h for x, y, w, h in rects)
    merged = merge_rects(rects, slack=10**9)
    assert len(merged) == 1
    for x, y, w, h in rects:
        mx, my, mw, mh = merged[0]
        assert mx <= x and my <= y and x + w <= mx + mw and y + h <= my + mh
    assert len(merge_rects([(0, 0, 10, 10), (1000, 1000, 10, 10)], slack=100)) == 2
    assert merge_rects([(0, 0, 10, 10), (10, 0, 10, 10)], slack=100) == [(0, 0, 20, 10)]
    assert intersect((0, 0, 10, 10), (5, 5, 10, 10)) == (5, 5, 5, 5)
    assert intersect((0, 0, 10, 10), (20, 0, 5, 5)) is None


@pytest.mark.parametrize("view", ["front", "three-quarter", "side"])
def test_two_passes_draw_what_culling_off_draws(gl_ctx, egg, view):
    """Front faces plus back faces inside the openings equals every face with culling off."""
    from puppeteer.render.camera import Camera
    size = (160, 160)
    scene = FaceScene(gl_ctx, egg)
    frames = FrameRenderer(gl_ctx, size, samples=4)
    cam = Camera.preset(view, egg.vertices)
    frames.render(scene, cam)
    fast = np.asarray(frames.read_image(), dtype=int)

    fbo = frames.target.fbo
    fbo.use()
    fbo.clear(depth=1.0)
    scene.background.draw(fbo)
    face = scene.face
    set_uniforms(face.program, u_view_proj=gl(cam.view_projection()), **face.studio.uniforms(cam))
    gl_ctx.enable(moderngl.DEPTH_TEST)
    gl_ctx.disable(moderngl.CULL_FACE)
    face.vao.render(moderngl.TRIANGLES)                        # skin.frag shades back faces too
    scene.eye_renderer.draw(cam, fbo)
    scene.lashes.draw(cam, fbo)                                # as the scene draws them, last
    reference = np.asarray(frames.target.read_image(), dtype=int)
    frames.release()
    scene.release()
    differ = np.abs(fast - reference).max(axis=2) > 2
    assert differ.mean() < 0.002                              # the same picture, bar a few MSAA edge pixels
