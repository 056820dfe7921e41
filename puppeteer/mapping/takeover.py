"""Soft takeover: what a physical control does when the face is not where the control is.

After a preset, a bank switch, a take playing back or a click on the panel, the face's value and
the fader's position disagree. Three remedies, chosen per mapping:

- ``jump``: the control sets the value at once (the face jumps to the fader).
- ``pickup``: the control does nothing until it reaches the current value (within ``band``) or
  crosses it; from then on it follows. No jump, but some dead travel.
- ``scaled``: the value moves in the direction of the hand, scaled so that it meets the control
  at the end of its travel: moving up from position p0 towards 1 takes the value from v to 1,
  moving down towards 0 takes it to 0. No jump and no dead travel. Once value and position agree
  (within ``band``) it follows directly. The first event after a change only records where the
  control is.

Everything is in the mapping's normalised 0..1 space. ``reset()`` is called when something else
moved the target, so the control has to take over again.
"""

from __future__ import annotations

MODES = ("jump", "pickup", "scaled")


class Takeover:
    def __init__(self, mode: str = "jump", band: float = 0.02) -> None:
        if mode not in MODES:
            raise ValueError(f"unknown takeover mode {mode!r}; valid: {', '.join(MODES)}")
        self.mode = mode
        self.band = band
        self.engaged = mode == "jump"
        self._last: float | None = None  # the control's previous position

    def reset(self) -> None:
        """Another writer changed the target: take over again before following."""
        self.engaged = self.mode == "jump"

    def __call__(self, position: float, current: float) -> float | None:
        """The new value for control ``position`` and the target's ``current`` value, or None
        for 'no change yet'."""
        last, self._last = self._last, position
        if self.engaged:
            return position
        if abs(position - current) <= self.band:
            self.engaged = True
            return position
        if self.mode == "pickup":
            if last is not None and (last - current) * (position - current) < 0:  # crossed it
                self.engaged = True
                return position
            return None
        # scaled
        if last is None or position == last:
            return None
        if position > last:
            out = current + (position - last) * (1.0 - current) / max(1e-9, 1.0 - last)
        else:
            out = current - (last - position) * current / max(1e-9, last)
        return min(1.0, max(0.0, out))
