"""The documented OSC address space (docs/osc.md) without a mapping: ``/puppeteer/jaw 0.7``.

``inputs.osc.addresses.direct_target`` turns an address under ``/puppeteer/`` into a face
target and level; this applies it to the face state, for events no mapping binding took (a
mapping that binds such an address wins). The target is checked against the control space
here (the OSC layer knows no muscle names): an address that names nothing (``/puppeteer/au/x``,
``/puppeteer/muscle/nose``) is counted by reason and changes nothing, never raises.
"""

from __future__ import annotations

from collections import Counter

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import ControlEvent
from puppeteer.inputs.osc.addresses import PREFIX, direct_target


class DirectTargets:
    """Writes ``/puppeteer/...`` events to the face state; ``stats`` counts what happened."""

    def __init__(self, state: FaceState) -> None:
        self.state = state
        self.stats: Counter[str] = Counter()

    def apply(self, ev: ControlEvent) -> bool:
        """True when ``ev`` addressed the direct space (whether or not it named a target)."""
        if not ev.control.startswith(PREFIX):
            return False
        found = direct_target(ev.control, float(ev.raw))
        if found is None:
            self.stats["malformed"] += 1
            return True
        target, level = found
        target = self._spelling(target)
        try:
            self.state.space.check_target(target)
        except UserError:
            self.stats["unknown"] += 1
            return True
        self.state.set(target, level)
        self.stats["written"] += 1
        return True

    def _spelling(self, target: str) -> str:
        """``au:AU1`` as the control space spells it (AU1 or AU01)."""
        if not target.startswith("au:AU"):
            return target
        number = int(target[5:])
        for name in (f"AU{number}", f"AU{number:02d}"):
            if name in self.state.space.action_units:
                return f"au:{name}"
        return target
