"""The ears of the default head: they stand out of the silhouette, lean out towards the back,
carry a rim over a bowl, and keep the head star-shaped (a ray from the centre leaves it once)."""

import numpy as np

from puppeteer.face.head import head_params
from puppeteer.face.head import ears as E
from puppeteer.face.head.shape import HeadShape


def ear_vertices(head):
    e = head_params()["ears"]
    v = head.vertices
    _, u, w = E.ear_coordinates(v, e)
    return v[(E.outline(u, w, e) < 0) & (np.abs(v[:, 0]) > e["centre"][0] - 1.0)]


def test_ears_stand_out_of_the_front_silhouette(head):
    e = head_params()["ears"]
    v = head.vertices
    ear = ear_vertices(head)
    assert len(ear) > 100                              # enough vertices for the rim and the bowl
    level = np.abs(v[:, 1] - e["centre"][1]) < 1.5
    beside = level & ((v[:, 2] > e["centre"][2] + 3.5) | (v[:, 2] < e["centre"][2] - 3.5))
    # from the front the ears reach well beyond the head in front of and behind them
    assert np.abs(ear[:, 0]).max() > np.abs(v[beside, 0]).max() + 0.8


def test_ears_lean_out_towards_the_back(head):
    e = head_params()["ears"]
    ear = ear_vertices(head)
    cz = e["centre"][2]
    front, back = ear[ear[:, 2] > cz + 0.6], ear[ear[:, 2] < cz - 0.6]
    assert np.abs(back[:, 0]).max() > np.abs(front[:, 0]).max() + 0.4
    # and the mesh is mirror-symmetric, so both ears do
    assert np.isclose(ear[:, 0].max(), -ear[:, 0].min())


def test_the_bowl_lies_below_the_rim():
    e = head_params()["ears"]
    (tu, tv, r1), _ = e["upper"], e["lower"]
    cu, cv = e["concha"][0] * e["half_depth"], e["concha"][1] * e["half_height"]
    bowl = E.outer_face(np.array([cu]), np.array([cv]), e)[0]
    # along a line from the bowl to the back of the ear: the highest point is near the edge
    s = np.linspace(0.0, 1.0, 200)
    u = cu + s * (tu + r1 - cu)
    v = cv + s * (tv - cv)
    h = E.outer_face(u, v, e)
    crest = np.argmax(h)
    assert h[crest] > bowl + 0.8
    assert -E.outline(u[crest:crest + 1], v[crest:crest + 1], e)[0] < 0.6     # the rim rolls at the edge
    assert h[(s > 0.3) & (s < 0.8)].min() < h[crest] - 0.2                   # a groove inside the rim


def test_rays_from_the_centre_leave_the_ears_once():
    params = head_params()
    shape = HeadShape(params)
    e = params["ears"]
    # rays through a grid over the right ear and its surroundings
    u, v = np.meshgrid(np.linspace(-2.6, 2.6, 27), np.linspace(-3.6, 3.6, 37))
    targets = E.ear_plane_to_head(u.ravel(), v.ravel(), np.full(u.size, 0.5), e)
    dirs = targets - shape.centre
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    r = np.linspace(4.0, 14.0, 600)
    pts = shape.centre + r[None, :, None] * dirs[:, None, :]
    inside = shape.field(pts) < 0
    exits = (inside[:, :-1] & ~inside[:, 1:]).sum(axis=1)
    assert inside[:, 0].all() and (exits == 1).all()


def test_ring_points_lie_on_their_rings():
    e = head_params()["ears"]
    pts = E.ear_rings(e)
    w, u, v = E.ear_coordinates(pts, e)
    sd = E.outline(u, v, e)
    depths = np.array(e["rings"]["depths"])
    nearest = np.abs(sd[:, None] + depths[None, :]).min(axis=1)
    assert nearest.max() < 0.02
    assert np.all(pts[:, 0] < 0)                        # the right ear; the left is its mirror
    assert np.allclose(w, np.maximum(E.ear_height(u, v, e), 0.0))
