"""Stages with auxiliary points and carried points: the solver and rig extension of the lips.

Toy stages on the synthetic face: auxiliary points that copy some vertices must move exactly like
those vertices (the muscles see them); a stage without ``sees_auxiliary`` only ever sees the
vertices; a carrying stage sets its points from the others' and the rig settles them at rest.
"""

from __future__ import annotations

import numpy as np
import pytest

from puppeteer.face import reference
from puppeteer.face.rig import FaceRig
from puppeteer.face.solver import COMBINE, Layout, Stage

MESH = reference.synthetic_face()
MUSCLES = reference.random_muscles(np.random.default_rng(8), MESH, 4)
# the auxiliary points copy some of the vertices the muscles move most (and a few they do not)
_MOVED = np.linalg.norm(FaceRig(MESH, MUSCLES).solve(np.full(4, 0.7)) - MESH.vertices, axis=1)
COPIED = np.r_[np.argsort(-_MOVED)[:9:3], np.flatnonzero(_MOVED == 0)[:3]]


class Copies(Stage):
    """Auxiliary points at some vertices' rest positions, with those vertices' region flags,
    carrying nothing and moving nothing itself (one idle control)."""

    names = ("idle",)
    low, high = np.zeros(1), np.ones(1)

    def __init__(self) -> None:
        self.layouts: list[Layout] = []

    def auxiliary(self) -> np.ndarray:
        return MESH.vertices[COPIED]

    def auxiliary_regions(self) -> np.ndarray:
        flags = np.zeros((len(COPIED), 11), dtype=bool)
        flags[np.arange(len(COPIED)), MESH.region[COPIED] - 1] = True
        return flags

    def bind(self, layout: Layout) -> None:
        self.layouts.append(layout)

    def motion_bound(self) -> np.ndarray:
        return np.zeros(len(MESH.vertices))

    def add_displacement(self, positions, amounts, delta, only=None) -> None:
        pass


class Midpoint(Copies):
    """Carries vertex 0 of the copied set: its displacement is the mean of two copies'."""

    names = ("idle_too",)

    def carried(self) -> np.ndarray:
        return np.array([COPIED[0]])

    def carry(self, delta: np.ndarray) -> None:
        own = self.layouts[-1].own
        delta[COPIED[0]] = 0.5 * (delta[own.start + 1] + delta[own.start + 2])


class Shapes(Stage):
    """Records the shapes of the arrays it is handed (it sees only the vertices)."""

    names = ("shapes",)
    low, high = np.zeros(1), np.ones(1)

    def __init__(self) -> None:
        self.seen: list[tuple] = []

    def motion_bound(self) -> np.ndarray:
        return np.zeros(len(MESH.vertices))

    def add_displacement(self, positions, amounts, delta, only=None) -> None:
        self.seen.append((positions.shape, delta.shape, positions.flags.c_contiguous))


@pytest.mark.parametrize("scheme", COMBINE)
def test_auxiliary_points_move_like_the_vertices_they_copy(scheme):
    stage, shapes = Copies(), Shapes()
    rig = FaceRig(MESH, MUSCLES, [stage, shapes])
    levels = np.r_[np.random.default_rng(1).random(4), 0.0, 0.6]
    points = rig.solve_points(levels, scheme)
    n = MESH.n_vertices
    assert points.shape == (n + len(COPIED), 3) and rig.n_auxiliary == len(COPIED)
    moved = np.linalg.norm(points[COPIED] - MESH.vertices[COPIED], axis=1)
    assert moved.max() > 0.05, "the muscles must reach some copied vertex for this to test anything"
    np.testing.assert_allclose(points[n:], points[COPIED], atol=1e-12)
    np.testing.assert_array_equal(rig.solve(levels, scheme), points[:n])
    assert stage.layouts[-1].own == slice(n, n + len(COPIED)) and stage.layouts[-1].n_vertices == n
    assert shapes.seen and all(p == (n, 3) and d == (n, 3) and c for p, d, c in shapes.seen)


def test_carried_points_follow_and_are_settled_at_rest():
    stage = Midpoint()
    rig = FaceRig(MESH, MUSCLES, [stage])
    own = stage.layouts[-1].own
    settled = 0.5 * (MESH.vertices[COPIED[1]] + MESH.vertices[COPIED[2]])
    np.testing.assert_array_equal(rig.mesh.vertices[COPIED[0]], settled)
    np.testing.assert_array_equal(rig.solve(np.zeros(5)), rig.mesh.vertices)
    for scheme in COMBINE:
        points = rig.solve_points(np.r_[np.full(4, 0.8), 0.0], scheme)
        np.testing.assert_allclose(points[COPIED[0]], 0.5 * (points[own.start + 1] + points[own.start + 2]),
                                   atol=1e-12)
    # carried whole: no muscle pair is spent on it
    assert COPIED[0] not in set(rig.muscle_stage.pv.tolist())


def test_auxiliary_points_do_not_widen_the_output():
    rig = FaceRig(MESH, MUSCLES, [Copies()])
    out = np.empty_like(MESH.vertices)
    result = rig.solve(np.full(5, 0.3), out=out)
    assert result is out and out.shape == MESH.vertices.shape
    with pytest.raises(ValueError):
        rig.solve(np.full(5, 0.3), out=np.empty((MESH.n_vertices + 1, 3)))


@pytest.mark.parametrize("cap", [1, 2, 3])
def test_rows_cut_at_a_cap_sum_to_the_same_step(cap):
    # the muscle step's layout cuts a vertex's pairs into rows of at most ``cap``; the sums
    # over the rows must give the same displacement as one row per vertex
    from puppeteer.face.waters import MuscleStage, PairBlock
    many = reference.random_muscles(np.random.default_rng(12), MESH, 12, spread=0.3)
    stage = MuscleStage(many, MESH.vertices, MESH.region)
    whole = PairBlock(stage._table, stage.pv, stage.pm, cap=10**6)
    cut = PairBlock(stage._table, stage.pv, stage.pm, cap=cap)
    assert len(cut.widths) <= cap < len(whole.widths) and len(cut._extra) > 0
    positions = MESH.vertices + np.random.default_rng(3).normal(0, 0.1, MESH.vertices.shape)
    a, b = np.zeros_like(positions), np.zeros_like(positions)
    whole.add_displacement(positions, 0.3, a)
    cut.add_displacement(positions, 0.3, b)
    assert np.abs(a).max() > 1e-3
    np.testing.assert_allclose(b, a, atol=1e-6)


def test_a_step_of_some_muscles_equals_a_block_of_their_pairs_alone():
    # the stage steps its full block with the other muscles masked out at the zone test (no
    # block per set of moving muscles, whose building cost more than the step under a live
    # random walk); the result must be what the moving muscles' pairs alone give
    from puppeteer.face.waters import MuscleStage, PairBlock
    rng = np.random.default_rng(21)
    many = reference.random_muscles(rng, MESH, 12, spread=0.3)
    stage = MuscleStage(many, MESH.vertices, MESH.region)
    positions = MESH.vertices + rng.normal(0, 0.1, MESH.vertices.shape)
    for trial in range(4):
        active = rng.random(len(many)) < 0.5
        active[trial] = True
        amounts = np.where(active, rng.uniform(0.05, 0.2, len(many)), 0.0)
        keep = active[stage.pm]
        alone = PairBlock(stage._table, stage.pv[keep], stage.pm[keep])
        a, b = np.zeros_like(positions), np.zeros_like(positions)
        alone.add_displacement(positions, amounts, a)
        stage.add_displacement(positions, amounts, b)
        assert np.abs(a).max() > 1e-3
        np.testing.assert_allclose(b, a, atol=1e-6)
        c = np.zeros_like(positions)
        stage.full.add_displacement(positions, amounts, c)      # unmasked: masked-out pairs add 0
        np.testing.assert_allclose(c, a, atol=1e-6)
