"""Strips between loops (puppeteer/face/head/loops.py): zipped by angle, every cell turns the
same way and each loop's edges are used once."""

import numpy as np
import pytest

from puppeteer.face.head import loops as L


def ring(n, radius, phase, wobble=0.0):
    a = phase + np.arange(n) * 2 * np.pi / n
    r = radius * (1 + wobble * np.sin(5 * a))
    return np.column_stack([r * np.cos(a), 0.7 * r * np.sin(a)])


@pytest.mark.parametrize("n_in, n_out, phase", [(30, 42, 0.1), (42, 54, 2.0), (12, 40, -1.0)])
def test_zip_by_angle_fills_the_strip_without_folds(n_in, n_out, phase):
    xy = np.vstack([ring(n_in, 1.0, 0.0), ring(n_out, 1.6, phase, wobble=0.08)])
    inner, outer = np.arange(n_in), np.arange(n_in, n_in + n_out)
    tri = L.zip_by_angle(inner, outer, xy)
    assert len(tri) == n_in + n_out
    p = xy[tri]
    a, b = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area = 0.5 * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    assert np.all(area > 0) or np.all(area < 0)          # one orientation, no cell folded
    total = 0.5 * abs(np.sum(xy[outer, 0] * np.roll(xy[outer, 1], -1) - np.roll(xy[outer, 0], -1) * xy[outer, 1])) \
        - 0.5 * abs(np.sum(xy[inner, 0] * np.roll(xy[inner, 1], -1) - np.roll(xy[inner, 0], -1) * xy[inner, 1]))
    assert np.isclose(np.abs(area).sum(), total)         # the cells tile the strip exactly
    e = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    edges, counts = np.unique(e, axis=0, return_counts=True)
    for loop in (inner, outer):
        own = np.sort(np.column_stack([loop, np.roll(loop, -1)]), axis=1)
        idx = [np.flatnonzero((edges == pair).all(axis=1)) for pair in own]
        assert all(len(i) == 1 and counts[i[0]] == 1 for i in idx)   # each loop edge once
