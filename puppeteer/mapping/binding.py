"""One live mapping entry: a control's events in, a normalised 0..1 value over time out.

The order of the stages, and why:
  absolute: jitter band -> shape (range, dead zones, invert, curve) -> takeover -> smoothing
            -> slew -> per-target output range.
            Hysteresis comes first because it fights the device's noise, smoothing after the
            takeover so that a pickup does not start from a stale filtered value.
  relative: steps decoded from the encoding (or the event's own signed step) accumulate from
            where the target is; no shape, no takeover (an encoder has no position to disagree).
  buttons:  intensity = shape(velocity) (or 1), then momentary / toggle / trigger envelope.
The normalised value becomes each target's value through that target's output range (the
mapping's ``out``, default the target's whole range), so one fader can drive both zygomatic
majors, or the jaw and a gaze axis with different ranges.
"""

from __future__ import annotations

from puppeteer.face.controls import ControlSpace, FaceState
from puppeteer.inputs.events import ControlEvent
from puppeteer.mapping import relative
from puppeteer.mapping.curves import Shape
from puppeteer.mapping.envelopes import Button, Envelope
from puppeteer.mapping.filters import Hysteresis, OneEuro, Slew
from puppeteer.mapping.spec import BindingSpec
from puppeteer.mapping.takeover import Takeover

_SETTLED = 1e-4


def target_range(space: ControlSpace, target: str) -> tuple[float, float, float]:
    """(low, high, rest) of a target in its own units."""
    if ":" in target:
        return 0.0, 1.0, 0.0
    c = space.control(target)
    return c.low, c.high, c.rest


def _reader(space: ControlSpace, target: str) -> tuple[int, bool, str]:
    """How ``FaceState.get`` finds ``target``: (level index or -1, True for an expression /
    False for an action unit, the name in its table)."""
    kind, _, name = target.partition(":")
    if name and kind in ("expression", "au"):
        space.check_target(target)
        return -1, kind == "expression", name
    space.control(target)
    return space.index[target], False, target


class Binding:
    def __init__(self, spec: BindingSpec, space: ControlSpace, ident: int) -> None:
        self.spec, self.id = spec, ident
        o = spec.options
        curve = o["curve"]
        points = ((0.0, 1.0), (0.0, 1.0))
        if isinstance(curve, tuple):
            points, curve = (tuple(curve[0]), tuple(curve[1])), "table"
        self.shape = Shape(o["in"][0], o["in"][1], o["deadzone"], o["center_deadzone"], o["invert"],
                           curve, o["gamma"], o["steepness"], points)
        self.targets: list[tuple[str, float, float, float]] = []
        for t in spec.targets:
            low, high, rest = target_range(space, t)
            lo, hi = o["out"] if o["out"] else (low, high)
            self.targets.append((t, lo, hi, rest))
        self.target_names = tuple(t for t, *_ in self.targets)
        self.first_target = self.target_names[0] if self.targets else ""
        self._space = space
        self._first = _reader(space, self.first_target) if self.targets else None
        self.mode = spec.mode
        self.takeover = Takeover(o["takeover"], o["pickup_band"])
        self.jitter = Hysteresis(o["jitter"]) if o["jitter"] > 0 else None
        self.button = (Button(self.mode, Envelope(o["attack"], o["hold"], o["release"]))
                       if self.mode in ("momentary", "toggle", "trigger") else None)
        s = o["smoothing"]  # buttons have their own envelope; smoothing would only blur it
        self.smooth = OneEuro(**s) if s is not None and self.button is None else None
        self.slew = Slew(o["slew"]) if o["slew"] > 0 else None
        self.acc = relative.Accumulator(o["step"]) if self.mode == "relative" else None
        self.goal: float | None = None    # normalised, after takeover
        self.value: float | None = None   # normalised, after smoothing and slew
        self.last_input: float | None = None
        self.last_event = float("-inf")   # when the hand last touched it (feedback waits)
        self._ease: Slew | None = None

    # -- state -----------------------------------------------------------------------------
    def first_level(self, state: FaceState) -> float:
        """The first target's current value in its own units (``state.get`` without parsing the
        name again: this runs for every event)."""
        first = self._first
        if first is None or state.space is not self._space:
            return state.get(self.first_target)
        index, table, name = first
        if index >= 0:
            return state.levels.item(index)     # a Python float, as float(levels[i]) but faster
        return (state.expressions if table else state.action_units).get(name, 0.0)

    def reference(self, state: FaceState) -> float:
        """The first target's current value in this binding's normalised space."""
        if not self.targets:
            return 0.0
        _, lo, hi, _ = self.targets[0]
        x = (self.first_level(state) - lo) / (hi - lo)
        x = x if x > 0.0 else 0.0           # min(1, max(0, x)) exactly (NaN -> 0), without two calls
        return x if x < 1.0 else 1.0

    def rest(self) -> float:
        t, lo, hi, rest = self.targets[0]
        return min(1.0, max(0.0, (rest - lo) / (hi - lo)))

    def retake(self, current: float, now: float) -> None:
        """Something else moved the target: take over again, filters restart from there."""
        self.takeover.reset()
        if self.acc:
            self.acc.reset()
        if self.smooth:
            self.smooth.reset(current, now)
        if self.slew:
            self.slew.reset(current, now)
        self.goal = self.value = current

    # -- events ----------------------------------------------------------------------------
    def feed(self, ev: ControlEvent, current: float, now: float) -> bool | str:
        """Take one event; True when the goal changed, "press" for an action's press edge."""
        self._ease = None
        smooth, slew = self.smooth, self.slew   # filters start where the face is, never from nowhere
        if smooth is not None and smooth.value is None:
            smooth.reset(current, now)
        if slew is not None and slew.value is None:
            slew.reset(current, now)
        if self.button is not None:
            return self._feed_button(ev, now)
        if self.mode == "relative":
            assert self.acc is not None          # made with the relative mode
            steps = ev.value if ev.relative else relative.decode(int(ev.raw), self.spec["encoding"])
            if self.spec["invert"]:
                steps = -steps
            self.goal = self.acc.add(steps, current)
            return True
        x = ev.value
        self.last_input = x
        if self.jitter:
            x = self.jitter(x)
        out = self.takeover(self.shape(x), current)
        if out is None:
            return False
        self.goal = out
        return True

    def _feed_button(self, ev: ControlEvent, now: float) -> bool | str:
        button = self.button
        assert button is not None               # called only for a button binding
        down = ev.velocity > 0.0 if ev.kind == "note" else ev.value >= 0.5
        if down == button.pressed:
            return False  # repeats of the same state (a CC button resending 127) change nothing
        if not down:
            button.release(now)
            return not self.spec.action
        if self.spec.action:
            button.pressed = True
            return "press"
        strength = ev.velocity if ev.kind == "note" else ev.value
        button.press(self.shape(strength) if self.spec["velocity"] else 1.0, now)
        return True

    def ease_to_rest(self, now: float) -> None:
        """The device is gone and the mapping says on_lost = "neutral"."""
        if not self.targets or self.value is None:
            return
        seconds = self.spec["ease"]
        rate = abs(self.value - self.rest()) / seconds if seconds > 0 else float("inf")
        self._ease = Slew(rate)
        self._ease.reset(self.value, now)
        self.goal = self.rest()
        self.takeover.reset()
        if self.button is not None:
            self.button = Button(self.mode, self.button.envelope)

    # -- time ------------------------------------------------------------------------------
    def update(self, now: float) -> bool:
        """Advance filters and envelopes to ``now``; True when ``value`` changed."""
        if self.button is not None and self._ease is None:
            self.goal = self.button.update(now)
        if self.goal is None:
            return False
        v = self.goal
        if self._ease is not None:
            v = self._ease(v, now)
        else:
            if self.smooth:
                v = self.smooth(v, now)
                if abs(v - self.goal) < _SETTLED:
                    v = self.goal
            if self.slew:
                v = self.slew(v, now)
        if v == self.value:
            return False
        self.value = v
        return True

    def busy(self, now: float) -> bool:
        """Still moving without new events (filter settling, envelope running, easing)."""
        if self.button is not None and self.button.animating(now):
            return True
        return self.goal is not None and self.value != self.goal

    def outputs(self) -> list[tuple[str, float]]:
        v = self.value or 0.0
        return [(t, lo + v * (hi - lo)) for t, lo, hi, _ in self.targets]

    def display(self, state: FaceState) -> float:
        """Where the control should be to show the face's value (for feedback)."""
        ref = self.reference(state)
        if self.button is not None:
            return 1.0 if ref >= 0.5 else 0.0
        if self.mode == "relative":
            return ref
        return self.shape.inverse(ref)
