"""Combine face deformations the paper's way (parallel, 3.1) or Waters' and Wang's, for comparison.

Everything that moves skin is a *stage*: a block of controls (the vector muscles now; the lip
surface, the jaw, the eyelids and the wrinkles can follow) that can say how far it moves the
vertices for a small increment of its controls, evaluated at the vertices' current positions.
``combine`` runs the stages under one of three schemes:

- ``parallel`` (the paper): contractions advance together in steps of ``dc``. In step s every
  control whose level is not yet reached advances by min(dc, what remains); all stages evaluate
  their displacements at the current positions, the displacements are summed and then applied.
  Repeat until every level is reached.
- ``sequential`` (Waters): one control after another, each taken to its level in the same steps of
  dc, starting from the positions the previous ones left (stage order, then control order).
- ``sum`` (Wang): every control taken to its level on its own, from rest, and the displacements
  summed.

The step ``dc`` is shared by all three schemes on purpose: a vertex that only one muscle reaches
then ends up in the same place whatever the scheme, so the schemes differ exactly where the paper
says they do, where zones of influence overlap. With ``dc >= 1`` every control takes one step,
which is literally Waters' (sequential) and Wang's (sum) formulation; parallel then equals sum.

The step schedule is a function of the levels alone: a control at level l takes
n = ceil(l / dc) steps (to 1e-9), dc each and l - (n - 1) dc in the last. No state is carried from
one call to the next, so the same levels give the same vertices bit for bit.

The Waters vector muscles are the stage of ``puppeteer.face.waters``. Extension point for later
stages: subclass ``Stage`` (names, low/high ranges, motion_bound, add_displacement) and pass it
to ``FaceRig(..., stages=[...])``; its controls then advance in the same parallel loop. A stage
must report how far it can move each vertex, so that the muscle stage widens its candidate pairs
(a jaw opening can carry a chin vertex into a muscle's zone).

Auxiliary points and carried points (the lip surface, 2.2). A stage may bring points of its own
that are not mesh vertices (``auxiliary``: the lip B-spline's control points); the rig solves
them together with the vertices, mesh vertices first, then every stage's block of auxiliary
points (``Layout``). Stages that model a field over space (the vector muscles, the jaw) set
``sees_auxiliary`` and are handed every point, so a control point moves exactly like a vertex
at its place; the others see only the vertices. A stage may also *carry* points: after every
stage has added its displacement for a step, ``carry`` rewrites the displacement of the points
it carries from the displacement of others (a lip vertex follows the surface of the control
points: one matrix product). Carrying is linear, so applied to rest positions it also says
where the carried points are at rest (``FaceRig`` settles them there once), and summing carried
steps from the settled rest keeps every carried point exactly where the carrying puts it. Points
no stage reads during a solve (``carried``: the lips proper, which the muscles skip) may instead
be placed once at the end (``finish``), which spares every step their share of the product.

Two optional hooks serve stages whose motion is not linear in their levels (the eyelids: a lid
must be exactly closed at 1 whatever the gaze or the levator do, which makes the closing
multiply the others). ``Stage.couple`` maps the levels set to the levels solved (a pure
function, applied by ``FaceRig.solve`` before the schedule is made; the paper's coupling of
closing and squeezing, 3.3). ``Stage.add_step`` is what ``combine`` calls: it also passes
``done``, the stage's levels that the positions of this step have already reached, and
``target``, the levels they will have reached at the end of the current run of steps (parallel:
the solve's levels, ``done`` the sum of the earlier steps' increments; sequential: the earlier
controls at their levels and the current one at its level, ``done`` the same with the current
control's progress; sum: the current control alone, from rest). A stage whose motion is a
closed-form function of its levels can then place it exactly in one step, and say so with
``Stage.stepped`` (False for those controls): they then take their whole level in the run's
first step instead of ceil(level / dc) steps, which spares the loop its empty steps. The default
``add_step`` ignores ``done`` and ``target`` and calls ``add_displacement``.

A third hook, ``Stage.add_rest_step``, is called instead of ``add_step`` for the steps that
``combine`` knows start from the rest positions (the parallel scheme's first step, the first of
every control in the sum scheme, the very first of the sequential one), with the solve's own rest
array: a stage whose step there is linear in its increments may keep it precomputed (the vector
muscles do; the default calls ``add_step``). The parallel scheme makes one schedule for every
stage's controls at once; the columns are independent, so it is each stage's schedule side by
side, and a stage is called for the steps its own controls take.
"""

from __future__ import annotations

import itertools
import math
import weakref
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from puppeteer.errors import UserError

COMBINE = ("parallel", "sequential", "sum")
DEFAULT_DC = 0.2
_STEP_EPS = 1e-9


def check_combine(scheme: str, dc: float) -> None:
    """Reject an unknown scheme or a step that is not a positive number (UserError)."""
    if scheme not in COMBINE:
        raise UserError(f"unknown combination scheme {scheme!r}; valid: {', '.join(COMBINE)}")
    if not (isinstance(dc, (int, float)) and math.isfinite(dc) and dc > 0.0):
        raise UserError(f"step dc {dc!r} must be a number greater than 0 (the paper uses 0.2)")


def schedule(levels: np.ndarray, dc: float) -> np.ndarray:
    """(S, C) increments per step for (C,) signed levels: |increment| <= dc, rows sum to levels."""
    levels = np.asarray(levels, dtype=np.float64)
    size = np.abs(levels)
    steps = np.ceil(size / dc - _STEP_EPS)             # 0 for a zero level (ceil of -1e-9)
    n = int(steps.max()) if len(steps) else 0
    if n <= 0:
        return np.zeros((0, len(levels)))
    done = np.arange(n, dtype=np.float64)[:, None]
    in_run = done < steps                              # the control still advances in this step
    done *= dc
    amounts = np.subtract(size, done)                  # > 0 wherever in_run
    np.minimum(amounts, dc, out=amounts)
    amounts *= np.copysign(in_run, levels)             # the sign; zero once the level is reached
    return amounts


@dataclass(frozen=True)
class Layout:
    """Where the points of a solve are: ``n_vertices`` mesh vertices, then auxiliary blocks.

    ``own`` is the slice of the stage being bound (empty for a stage without auxiliary points);
    ``rest`` the (P, 3) rest positions of every point (read only).
    """

    n_vertices: int
    n_points: int
    own: slice
    rest: np.ndarray


class Stage(ABC):
    """A block of face controls that displaces vertices in small increments.

    Subclasses set ``names`` (their controls, in the order of every ``amounts`` array) and
    ``low``/``high`` (valid levels, (C,) arrays), and implement the two methods below. The
    optional parts (auxiliary points, ``bind``, ``carry``, ``rigid``) default to nothing.
    """

    names: tuple[str, ...]
    low: np.ndarray
    high: np.ndarray
    #: True: ``add_displacement`` gets every point (vertices and auxiliary points); False: the
    #: first ``n_vertices`` rows only (views of the same arrays).
    sees_auxiliary: bool = False

    def auxiliary(self) -> np.ndarray:
        """(A, 3) rest positions of points this stage adds to the solve (default: none)."""
        return np.zeros((0, 3))

    def auxiliary_regions(self) -> np.ndarray:
        """(A, 11) bool: which regions' muscles may move each auxiliary point (the cut-off)."""
        return np.zeros((len(self.auxiliary()), 11), dtype=bool)

    def bind(self, layout: Layout) -> None:
        """Called once by the rig before any solve, with the layout of every point."""

    def carried(self) -> np.ndarray:
        """Indices of the points whose whole displacement ``carry`` sets (other stages may skip
        them). Valid after ``bind``; default none."""
        return np.zeros(0, dtype=np.intp)

    def carry(self, delta: np.ndarray) -> None:
        """Rewrite, in place, the (P, 3) ``delta`` of the points this stage carries (default: none).

        Called after every stage has added its displacement for a step; must be linear in delta.
        """

    def finish(self, points: np.ndarray) -> None:
        """Set, in place, the final (P, 3) ``points`` this stage carries whole (``carried``) once
        the steps are done (default: nothing). No stage reads those points during a solve, so a
        stage may place them here rather than in every step's ``carry``; at rest (the rig
        settles its mesh with ``carry``) both must agree."""

    def rigid(self, levels: np.ndarray) -> dict[str, np.ndarray]:
        """(4, 4) transforms of rigid parts that follow this stage at ``levels`` (the lower
        teeth follow the jaw), by name; default none."""
        return {}

    #: (C,) bool, the controls that advance in steps of dc; None (the default) means all. The
    #: others must have a closed-form motion that ``add_step`` places exactly from ``done`` and
    #: ``target``: they take their whole level in the first step of a run. Set it once (when the
    #: stage is built): the parallel scheme keeps what it derives from it per set of stages.
    stepped: np.ndarray | None = None

    @abstractmethod
    def motion_bound(self) -> np.ndarray:
        """(N,) or (P,) the farthest, in cm, this stage can move each vertex (or point) over a
        whole solve; np.inf where it cannot say (the muscle stage then keeps every flagged pair)."""

    @abstractmethod
    def add_displacement(self, positions: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                         only: int | None = None) -> None:
        """Add into ``delta`` (N, 3) the displacement caused by increments ``amounts`` (C,).

        ``positions`` (N, 3) are the current vertex positions (read only). ``only`` = j promises
        that every amount but the j-th is zero, so the stage may skip the others.
        """

    def add_step(self, positions: np.ndarray, done: np.ndarray, amounts: np.ndarray,
                 delta: np.ndarray, only: int | None = None, target: np.ndarray | None = None) -> None:
        """One step of ``combine``: as ``add_displacement``, also given ``done`` (C,), the levels the
        ``positions`` have reached, and ``target`` (C,), the levels at the end of the current run
        (see the module docstring; both read only). Override when the motion depends on them."""
        self.add_displacement(positions, amounts, delta, only)

    def add_rest_step(self, rest: np.ndarray, done: np.ndarray, amounts: np.ndarray, delta: np.ndarray,
                      only: int | None = None, target: np.ndarray | None = None) -> None:
        """``add_step`` for a step that ``combine`` knows starts from the rest positions: the
        parallel scheme's first step, every control's first in the sum scheme and the first of
        the sequential one. ``rest`` is then the very array the solve started from (read only).
        A stage whose step at rest is linear in its increments may precompute it (the vector
        muscles keep it as one sparse matrix); the default is ``add_step``."""
        self.add_step(rest, done, amounts, delta, only, target)

    def couple(self, levels: np.ndarray) -> np.ndarray:
        """(C,) levels to solve for the (C,) levels set: identity unless the stage couples its
        controls. Must be a pure function, within ``low``/``high``; never modifies ``levels``."""
        return levels


def stage_schedule(stage: Stage, levels: np.ndarray, dc: float) -> np.ndarray:
    """``schedule`` for a stage: its unstepped controls (``Stage.stepped``) all in the first row."""
    if stage.stepped is None:
        return schedule(levels, dc)
    plan = schedule(np.where(stage.stepped, levels, 0.0), dc)
    once = np.where(stage.stepped, 0.0, levels)
    if once.any():
        if not len(plan):
            plan = np.zeros((1, len(levels)))
        plan[0] += once
    return plan


def combine(rest: np.ndarray, stages: Sequence[Stage], levels: Sequence[np.ndarray],
            scheme: str = "parallel", dc: float = DEFAULT_DC, out: np.ndarray | None = None,
            n_vertices: int | None = None) -> np.ndarray:
    """(P, 3) points for per-stage ``levels`` from ``rest`` (P, 3) under ``scheme``.

    The first ``n_vertices`` rows are mesh vertices (default: all rows); stages that do not set
    ``sees_auxiliary`` see only those. Stages always see C-contiguous float64 positions and deltas.
    """
    check_combine(scheme, dc)
    if out is None:
        out = np.empty(rest.shape)
    elif out.shape != rest.shape or out.dtype != np.float64 or not out.flags.c_contiguous:
        raise ValueError(f"out must be a C-contiguous float64 array of shape {rest.shape}")
    n = len(rest) if n_vertices is None else n_vertices

    def seen(stage: Stage, array: np.ndarray) -> np.ndarray:
        return array if stage.sees_auxiliary else array[:n]

    carriers = [stage for stage in stages if type(stage).carry is not Stage.carry]
    finishers = [stage for stage in stages if type(stage).finish is not Stage.finish]
    out[...] = rest
    delta = np.empty(rest.shape)
    if scheme == "parallel":
        _parallel(stages, levels, dc, rest, out, delta, seen, carriers)
        for stage in finishers:
            stage.finish(out)
        return out
    moved = np.zeros_like(rest) if scheme == "sum" else None
    pristine = True                            # nothing has moved yet: the next step starts at rest
    for stage, lv in zip(stages, levels):
        reached = np.zeros(len(lv))
        for j in np.flatnonzero(lv):
            own = rest.copy() if scheme == "sum" else out
            pristine = pristine or scheme == "sum"
            amounts = np.zeros(len(lv))
            if moved is not None:
                reached.fill(0.0)
            goal = reached.copy()
            goal[j] = lv[j]
            stepped = stage.stepped is None or stage.stepped[j]
            for a in (schedule(lv[j:j + 1], dc)[:, 0] if stepped else lv[j:j + 1]):
                amounts[j] = a
                delta.fill(0.0)
                if pristine:
                    stage.add_rest_step(seen(stage, rest), reached, amounts, seen(stage, delta), only=int(j),
                                        target=goal)
                else:
                    stage.add_step(seen(stage, own), reached, amounts, seen(stage, delta), only=int(j), target=goal)
                pristine = False
                for carrier in carriers:
                    carrier.carry(delta)
                own += delta
                reached[j] += a
            if moved is not None:
                moved += own - rest
    if moved is not None:
        out += moved
    for stage in finishers:
        stage.finish(out)
    return out


class _Columns:
    """The parts of the parallel scheme's bookkeeping that depend on the stages alone (derived
    data, kept per set of stages): where each stage's controls lie among all of them, and the
    stepped ones together (None: all stepped)."""

    def __init__(self, stages: Sequence[Stage], sizes: tuple[int, ...]) -> None:
        self.refs: tuple = ()         # weak references to the stages, once cached (keep no rig alive)
        self.marks = tuple(stage.stepped for stage in stages)
        bounds = list(itertools.accumulate(sizes, initial=0))
        self.slices = [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:])]
        self.stepped = None if all(m is None for m in self.marks) else np.concatenate(
            [np.ones(n, bool) if m is None else np.asarray(m, dtype=bool) for m, n in zip(self.marks, sizes)])
        # which stages have controls, and where their columns start (for one reduceat per solve)
        self.owners = [i for i, n in enumerate(sizes) if n]
        self.starts = np.array([bounds[i] for i in self.owners], dtype=np.intp)

    def fits(self, stages: Sequence[Stage]) -> bool:
        return len(stages) == len(self.refs) and all(
            a is b() and a.stepped is m for a, b, m in zip(stages, self.refs, self.marks))


_COLUMNS: dict[tuple, _Columns] = {}


def _columns(stages: Sequence[Stage], levels: Sequence[np.ndarray]) -> _Columns:
    """The ``_Columns`` of ``stages`` (cached by the stages' identity and their ``stepped``)."""
    sizes = tuple(len(lv) for lv in levels)
    key = (*map(id, stages), *sizes)
    found = _COLUMNS.get(key)
    if found is None or not found.fits(stages):
        found = _Columns(stages, sizes)
        try:
            found.refs = tuple(weakref.ref(stage) for stage in stages)
        except TypeError:                   # a stage that takes no weak reference: not kept
            return found
        if len(_COLUMNS) >= 32:
            _COLUMNS.clear()
        _COLUMNS[key] = found
    return found


def _parallel(stages: Sequence[Stage], levels: Sequence[np.ndarray], dc: float, rest: np.ndarray,
              out: np.ndarray, delta: np.ndarray, seen, carriers: Sequence[Stage]) -> None:
    """The paper's scheme, in place on ``out``: one schedule for every stage's controls at once
    (columns are independent, so this is each stage's ``stage_schedule`` side by side), each
    stage called for the steps its own controls take."""
    columns = _columns(stages, levels)
    values = np.concatenate(levels) if len(levels) > 1 else np.asarray(levels[0], dtype=np.float64)
    stepped = columns.stepped
    if stepped is not None:
        plan = schedule(np.where(stepped, values, 0.0), dc)
        once = np.where(stepped, 0.0, values)
        if once.any():
            if not len(plan):
                plan = np.zeros((1, len(values)))
            plan[0] += once
    else:
        plan = schedule(values, dc)
    if not len(plan):
        return
    # reached before step s: the increments of the steps before it, summed in order
    reached = np.cumsum(plan, axis=0)
    none = np.zeros(len(values))
    # whether each stage advances in each step: its controls' nonzero increments come first
    moves = np.logical_or.reduceat(plan != 0.0, columns.starts, axis=1).tolist()
    calls = [(stages[i], levels[i], columns.slices[i]) for i in columns.owners]
    for s, row in enumerate(moves):
        delta.fill(0.0)
        done = reached[s - 1] if s else none
        amounts = plan[s]
        for (stage, lv, cols), moving in zip(calls, row):
            if moving:
                step = stage.add_rest_step if s == 0 else stage.add_step
                step(seen(stage, rest if s == 0 else out), done[cols], amounts[cols], seen(stage, delta), target=lv)
        for stage in carriers:
            stage.carry(delta)
        out += delta
