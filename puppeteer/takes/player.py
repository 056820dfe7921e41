"""Playing a take: a state source that writes the take's face state for the moment being drawn.

Sampling is deterministic: at a recorded frame time the recorded state comes back exactly (no
arithmetic on it), between frames the levels are interpolated linearly (``interpolate="linear"``)
or held from the earlier frame (``"hold"``), before the first and after the last frame the end
frames are held. The same times always give the same states, whatever was sampled before.

Under live input (the overdub of the live app) the ``mode`` decides who wins, per target:

- ``take``: the take writes every target it has (plain playback);
- ``override``: a target that something else (the mapping engine, the panel) changed since the
  player last wrote it (or, before its first write, that is away from rest) is left to the live
  value until it has been still for ``release`` seconds, then the take takes it back;
- ``add``: the take's offset from rest is added to the live value (clipped to the range).
"""

from __future__ import annotations

import numpy as np

from puppeteer.errors import UserError, unknown_name
from puppeteer.face.controls import FaceState
from puppeteer.takes.take import Take
from puppeteer.takes.transport import Transport

MODES = ("take", "override", "add")
INTERPOLATIONS = ("linear", "hold")


class TakePlayer:
    """StateSource playing ``take``; ``transport`` maps the loop's clock to take time.

    Without a transport the ``time`` given to ``apply`` is the take time itself (export and
    tests step it exactly). ``targets`` limits playback to some targets (default: all).
    """

    def __init__(self, take: Take, transport: Transport | None = None, mode: str = "take",
                 interpolate: str = "linear", targets: list[str] | None = None, release: float = 0.5) -> None:
        if mode not in MODES:
            raise UserError(f"unknown playback mode {mode!r}; valid: {', '.join(MODES)}")
        if interpolate not in INTERPOLATIONS:
            raise UserError(f"unknown interpolation {interpolate!r}; valid: {', '.join(INTERPOLATIONS)}")
        if take.n_frames == 0:
            raise UserError(f"take {take.path or ''} has no frames to play".replace("  ", " "))
        self.take = take
        self.transport = transport
        self.mode = mode
        self.interpolate = interpolate
        self.release = release
        wanted = set(targets) if targets is not None else None
        if wanted is not None:
            missing = wanted - set(take.targets)
            if missing:
                raise unknown_name("take target", sorted(missing)[0], take.targets)
        self._columns = [(j, t) for j, t in take.playable if wanted is None or t in wanted]
        self._rest = np.array(take.header.get("rest") or [0.0] * len(take.targets), dtype=np.float64)
        self._plan: tuple[object, list] | None = None
        self._written: dict[int, float] = {}
        self._seen: dict[int, float] = {}
        self._live: dict[int, float] = {}
        self._base: dict[int, float] = {}
        self.position = 0.0

    # -- sampling --------------------------------------------------------------------------------
    def sample(self, t: float) -> np.ndarray:
        """(T,) levels of every take target at take time ``t`` (a copy)."""
        times, values = self.take.times, self.take.values
        if t <= times[0]:
            return values[0].copy()
        if t >= times[-1]:
            return values[-1].copy()
        k = int(np.searchsorted(times, t, side="right")) - 1
        if times[k] == t or self.interpolate == "hold":
            return values[k].copy()
        frac = (t - times[k]) / (times[k + 1] - times[k])
        return values[k] + (values[k + 1] - values[k]) * frac

    def state_at(self, t: float, state: FaceState | None = None) -> FaceState:
        """A FaceState holding the take at time ``t`` (mode ``take``; for export and tests)."""
        state = state if state is not None else FaceState(self.take.space)
        state.neutral()
        self._write_all(state, self.sample(t))
        return state

    # -- StateSource -----------------------------------------------------------------------------
    def apply(self, time: float, state: FaceState) -> None:
        pos = self._position(time)
        self.position = pos
        row = self.sample(float(self.take.times[0]) + pos)
        if self.mode == "take":
            self._write_all(state, row)
        else:
            self._mix(time, state, row)

    def _position(self, time: float) -> float:
        """Take time for loop time ``time``: the transport's, or ``time`` itself without one."""
        return time if self.transport is None else self.transport.position(time)

    def withdraw(self, state: FaceState) -> None:
        """Take the take's values out of ``state`` (when it stops or another replaces it): each
        target still holding what the player last wrote goes back to rest; what live input holds
        stays."""
        for j, kind, key, _low, _high in self._targets_for(state):
            written = self._written.get(j)
            if written is not None and self._read(state, kind, key) == written:
                self._put(state, kind, key, float(self._rest[j]))
        self._written.clear()

    def close(self) -> None:
        self._written.clear()

    # -- writing ---------------------------------------------------------------------------------
    def _targets_for(self, state: FaceState) -> list:
        """(column, kind, key, low, high) for each played target in ``state``'s space (cached)."""
        if self._plan is None or self._plan[0] is not state.space:
            plan: list[tuple[int, str, str | int, float, float]] = []
            space = state.space
            for j, target in self._columns:
                kind, _, name = target.partition(":")
                if name and kind == "expression" and name in space.expressions:
                    plan.append((j, "expression", name, 0.0, 1.0))
                elif name and kind == "au" and name in space.action_units:
                    plan.append((j, "au", name, 0.0, 1.0))
                elif not name and target in space.index:
                    c = space.control(target)
                    plan.append((j, "level", space.index[target], c.low, c.high))
            self._plan = (space, plan)
        return self._plan[1]

    @staticmethod
    def _read(state: FaceState, kind: str, key) -> float:
        if kind == "level":
            return float(state.levels[key])
        return (state.expressions if kind == "expression" else state.action_units).get(key, 0.0)

    @staticmethod
    def _put(state: FaceState, kind: str, key, value: float) -> None:
        if kind == "level":
            state.levels[key] = value
            return
        table = state.expressions if kind == "expression" else state.action_units
        if value:
            table[key] = value
        else:
            table.pop(key, None)  # as FaceState keeps them: an intensity of 0 is no entry

    def _write_all(self, state: FaceState, row: np.ndarray) -> None:
        written = self._written
        for j, kind, key, low, high in self._targets_for(state):
            v = float(row[j])
            v = v if low <= v <= high else min(high, max(low, v))
            self._put(state, kind, key, v)
            written[j] = v

    def _mix(self, time: float, state: FaceState, row: np.ndarray) -> None:
        for j, kind, key, low, high in self._targets_for(state):
            now = self._read(state, kind, key)
            written = self._written.get(j)
            # moved by something else: since the player wrote it, or (the first time it is seen) away from rest
            if written is not None:
                outside = now != written
            else:
                outside = j not in self._seen and now != self._rest[j]
            if self.mode == "override":
                if outside or (j in self._live and now != self._seen.get(j)):
                    self._live[j] = time             # live moved it: keep hands off
                self._seen[j] = now
                if j in self._live and time - self._live[j] <= self.release:
                    self._written.pop(j, None)
                    continue
                self._live.pop(j, None)
                value = float(row[j])
            else:  # add
                if written is None or outside:
                    self._base[j] = now
                value = self._base[j] + float(row[j]) - float(self._rest[j])
            value = min(high, max(low, value))
            self._put(state, kind, key, value)
            self._written[j] = value
            self._seen[j] = value
