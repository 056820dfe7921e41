"""Meshes from outside: coordinates bounded, midline rounding does not change a vertex's side,
landmarks that do not fit are named."""

import numpy as np
import pytest

from puppeteer.errors import UserError
from puppeteer.face.anymesh.obj import parse_obj
from puppeteer.face.anymesh.transfer import midline_tolerance, nearest


def test_midline_vertices_keep_their_side_whatever_the_rounding(head):
    # an OBJ written with six significant digits and placed lands its midline ~1e-5 of its size off
    # zero, on either side; both must take the region of the subject's right, as an exact zero does
    vertices = np.asarray(head.vertices, dtype=np.float64)
    on_midline = vertices[np.argsort(np.abs(vertices[:, 0]))[:40]].copy()
    span = float(np.ptp(vertices, axis=0).max())
    regions = []
    for offset in (0.0, 1e-5 * span, -1e-5 * span):
        query = on_midline.copy()
        query[:, 0] = offset
        regions.append(nearest(head, vertices, np.vstack([query, vertices]))[0][:len(query)])
    assert (regions[0] == regions[1]).all() and (regions[0] == regions[2]).all()
    assert midline_tolerance(vertices) == pytest.approx(1e-4 * span)


@pytest.mark.parametrize("line", ["v 1e308 0 0", "v 0 -1e12 0", "v 0 0 1e300"])
def test_an_absurd_coordinate_is_refused_naming_the_limit(line):
    with pytest.raises(UserError, match="1e\\+06"):
        parse_obj(f"v 0 0 0\nv 1 0 0\n{line}\nf 1 2 3\n", "m.obj")


def test_a_landmark_of_another_mesh_is_named_not_a_crossing_contour():
    import dataclasses

    from puppeteer.face.anymesh.fit import rig_face
    from puppeteer.face.anymesh.landmark_file import load_landmarks
    from puppeteer.face.anymesh.obj import load_obj
    from tests.anymesh_support import MP_LANDMARKS, MP_OBJ
    obj, marks = load_obj(MP_OBJ), load_landmarks(MP_LANDMARKS)
    v = obj.vertices
    mouth = 0.5 * (v[marks.indices["mouth_corner_right"]] + v[marks.indices["mouth_corner_left"]])
    used = set(marks.indices.values())
    near_mouth = next(int(i) for i in np.argsort(np.linalg.norm(v - mouth, axis=1)) if int(i) not in used)
    moved = dataclasses.replace(marks, indices=dict(marks.indices, forehead_top=near_mouth))
    with pytest.raises(UserError, match=r"landmarks that do not fit this face: forehead_top \(\d+\.\d cm off\)"):
        rig_face(obj.vertices, obj.triangles, moved, "m.obj")
