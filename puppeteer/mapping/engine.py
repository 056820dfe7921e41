"""The mapping engine: control events in, face-state changes, app actions and feedback out.

The main loop calls ``step(events, now)`` once per frame with what it drained from the event
queue. The engine knows no devices: events are matched to bindings by control address (and by
the binding's device selector), app actions go to callbacks the app registers with
``on_action``, and feedback goes to whichever attached sources report a matching device. It
writes a target only when one of its bindings produced a new value, so presets, the panel and
take playback can set the face too; a binding notices such an outside change (the target no
longer holds what the engine last wrote) and takes over again according to its takeover mode.

A mapping is swapped in only after it loaded completely (``try_load`` keeps the previous one
and returns the one-line error), so a typo in a hot-reloaded file never takes the face down.
"""

from __future__ import annotations

import math

import logging
import time
from collections import Counter, OrderedDict, defaultdict
from pathlib import Path
from typing import Callable

from puppeteer.errors import UserError
from puppeteer.face.controls import FaceState
from puppeteer.inputs.events import ControlEvent
from puppeteer.inputs.select import selects
from puppeteer.mapping.binding import Binding, target_range
from puppeteer.mapping.combine import combine
from puppeteer.mapping.direct import DirectTargets
from puppeteer.mapping.feedback import Feedback
from puppeteer.mapping.loader import Mapping, load_mapping, merge

log = logging.getLogger(__name__)
ActionCallback = Callable[[str | None, ControlEvent], None]


def any_channel(control: str) -> str:
    """The wildcard form of a channelled control address, as a binding names it when it listens
    on every channel: ``cc:3:7`` -> ``cc:*:7`` (the engine knows the address form, not the device)."""
    kind, _, rest = control.partition(":")
    _, sep, number = rest.partition(":")
    return f"{kind}:*{sep}{number}"


class MappingEngine:
    status_interval = 0.1   # how often device loss is checked (s)
    max_activity = 512
    max_routes = 4096       # (device, control) pairs whose bindings are kept looked up

    def __init__(self, state: FaceState, mapping: Mapping | None = None) -> None:
        self.state = state
        self.mapping: Mapping | None = None
        self.bindings: list[Binding] = []
        self.sources: list = []
        self.stats: Counter[str] = Counter()
        self.by_device: defaultdict[str, Counter[str]] = defaultdict(Counter)   # matched/unmatched
        self.unhandled_actions: Counter[str] = Counter()
        self.activity: OrderedDict[tuple[str, str], tuple[float, float]] = OrderedDict()
        self._actions: dict[str, list[ActionCallback]] = defaultdict(list)
        self._observers: tuple[Callable[[ControlEvent], None], ...] = ()
        self._index: dict[str, list[Binding]] = {}
        self._wild: dict[str, list[Binding]] = {}
        self._routes: dict[tuple[str, str], tuple[Binding, ...]] = {}   # (control, device) -> bindings
        self._live: set[Binding] = set()
        self._written: dict[str, float] = {}
        self._contrib: dict[str, dict[int, float]] = defaultdict(dict)
        self._moved: dict[str, int] = {}   # target -> binding the hand moved last ("latest")
        self._device_state: dict[str, str] = {}
        self._next_status = 0.0
        self.feedback = Feedback(self)
        self.direct = DirectTargets(state)     # docs/osc.md's /puppeteer/ space, mapping or not
        if mapping is not None:
            self.use(mapping)

    # -- configuration ---------------------------------------------------------------------
    def load(self, *paths: Path | str) -> Mapping:
        """Load and use one or more mapping files (played together); UserError, and the old
        mapping kept, if any of them is bad."""
        if not paths:
            raise TypeError("MappingEngine.load() needs at least one mapping file (a Mapping goes to use())")
        mapping = merge([load_mapping(p, self.state.space) for p in paths])
        self.use(mapping)
        return mapping

    def try_load(self, *paths: Path | str) -> str | None:
        """Like ``load`` but returns the error line instead of raising (hot reload)."""
        try:
            self.load(*paths)
        except UserError as exc:
            log.warning("%s", exc)
            return str(exc)
        return None

    def use(self, mapping: Mapping) -> None:
        bindings = [Binding(spec, self.state.space, i) for i, spec in enumerate(mapping.bindings)]
        index: dict[str, list[Binding]] = defaultdict(list)
        wild: dict[str, list[Binding]] = defaultdict(list)
        for b in bindings:
            (wild if ":*" in b.spec.address else index)[b.spec.address].append(b)
        self.mapping, self.bindings = mapping, bindings
        self._index, self._wild = dict(index), dict(wild)
        self._routes = {}
        self._live.clear()
        self._contrib.clear()
        self._moved.clear()
        self.feedback.reset()

    def on_action(self, name: str, callback: ActionCallback) -> None:
        """Call ``callback(arg, event)`` when a control fires ``name`` (e.g. "preset", arg "smile")."""
        self._actions[name].append(callback)

    def observe(self, callback: Callable[[ControlEvent], None]) -> None:
        """Also hand every event to ``callback`` (MIDI learn, recorders, the overlay)."""
        self._observers = (*self._observers, callback)   # a new tuple: a running step keeps its own

    def attach(self, source) -> None:
        """Use ``source`` for device status (hold/ease on loss) and feedback."""
        if source not in self.sources:
            self.sources.append(source)

    # -- the per-frame entry point ---------------------------------------------------------
    def step(self, events: list[ControlEvent], now: float | None = None) -> None:
        now = time.monotonic() if now is None else now
        if events:
            # the counters are added once per step, by (device, outcome): three Counter updates
            # an event cost more than the rest of an unbound event's path
            tally: dict[tuple[str, str], int] = {}
            apply = self._apply
            for ev in events:
                key = (ev.device, apply(ev, now))
                tally[key] = tally.get(key, 0) + 1
            self._count(tally)
        self.update(now)

    def process(self, ev: ControlEvent, now: float) -> None:
        """Apply one event (``step`` does this for each of a frame's events)."""
        self._count({(ev.device, self._apply(ev, now)): 1})

    def _count(self, tally: dict[tuple[str, str], int]) -> None:
        stats, by_device = self.stats, self.by_device
        for (device, outcome), n in tally.items():
            stats["events"] += n
            stats[outcome] += n
            by_device[device][outcome] += n

    def _apply(self, ev: ControlEvent, now: float) -> str:
        """Feed one event to its bindings; its outcome: matched, unmatched or non_finite."""
        if not _finite(ev):
            # a NaN or infinity (a replayed take's null, a device's junk) reaches no observer,
            # recorder or filter: one would hold a smoothed binding at NaN for good
            return "non_finite"
        for observer in self._observers:
            observer(ev)
        key = (ev.device, ev.control)
        activity = self.activity
        activity[key] = (ev.value, ev.timestamp)
        activity.move_to_end(key)
        if len(activity) > self.max_activity:
            activity.popitem(last=False)
        found = self._routes.get(key)
        if found is None:
            found = self._route(ev.control, ev.device)
        if found:
            for b in found:
                self._feed(b, ev, now)
            return "matched"
        if self.direct.apply(ev):
            return "matched"          # /puppeteer/... with no binding: the face target itself
        return "unmatched"

    def _route(self, control: str, device: str) -> tuple[Binding, ...]:
        """The bindings an event of ``device`` on ``control`` feeds, in mapping order: exact
        addresses first, then the any-channel ones; kept per (device, control) pair until the
        next ``use`` (bounded: a device sending endless new addresses only refills it)."""
        found = list(self._index.get(control, ()))
        if self._wild:
            found += self._wild.get(any_channel(control), [])
        routed = tuple(b for b in found if selects(b.spec.device, device))
        if len(self._routes) >= self.max_routes:
            self._routes.clear()
        self._routes[(device, control)] = routed
        return routed

    def _feed(self, b: Binding, ev: ControlEvent, now: float) -> None:
        state = self.state
        current = b.reference(state)
        if b.targets:
            written = self._written.get(b.first_target)
            if written is not None and abs(b.first_level(state) - written) > 1e-9:
                b.retake(current, now)          # something else moved the target
        b.last_event = now
        result = b.feed(ev, current, now)
        if result == "press":
            self._fire(b, ev)
        elif result:
            self._live.add(b)
            moved, ident = self._moved, b.id
            for target in b.target_names:
                moved[target] = ident

    def _fire(self, b: Binding, ev: ControlEvent) -> None:
        name = b.spec.action
        assert name is not None                 # fired only for an action binding
        self.stats["actions"] += 1
        callbacks = self._actions.get(name)
        if not callbacks:
            self.unhandled_actions[name] += 1
            return
        for callback in callbacks:
            try:
                callback(b.spec.action_arg, ev)
            except Exception:  # an app callback failing must not stop the input pipeline
                log.exception("action %s failed", name)
                self.stats["action_errors"] += 1

    def update(self, now: float) -> None:
        """Advance smoothing, envelopes and easing; write changed targets; send feedback."""
        if now >= self._next_status:
            self._next_status = now + self.status_interval
            self._check_devices(now)
        dirty: dict[str, int] = {}
        for b in list(self._live):
            if b.update(now):
                for target, value in b.outputs():
                    self._contrib[target][b.id] = value
                    dirty[target] = b.id
            if not b.busy(now):
                self._live.discard(b)
        for target, latest in dirty.items():
            moved = self._moved.get(target)
            if moved in self._contrib[target]:
                latest = moved
            low, high, _ = target_range(self.state.space, target)
            mode = self.bindings[latest].spec["combine"]
            self.state.set(target, combine(mode, self._contrib[target], latest, low, high))
            self._written[target] = self.state.get(target)
        self.stats["writes"] += len(dirty)
        self.feedback.update(now)

    def _check_devices(self, now: float) -> None:
        current: dict[str, str] = {}
        for source in self.sources:
            current.update(source.device_status())
        for device, status in current.items():
            was = self._device_state.get(device)
            if status == "lost" and was == "connected":
                self._device_lost(device, current, now)
        self._device_state = current

    def _device_lost(self, device: str, current: dict[str, str], now: float) -> None:
        still = [d for d, s in current.items() if s == "connected" and d != device]
        for b in self.bindings:
            if b.spec["on_lost"] != "neutral" or not b.targets or not selects(b.spec.device, device):
                continue
            if any(selects(b.spec.device, d) for d in still):
                continue  # another matching device still drives it
            b.ease_to_rest(now)
            self._live.add(b)
        self.stats["devices_lost"] += 1


def _finite(ev: ControlEvent) -> bool:
    """True when the event's value, velocity and time are finite numbers."""
    try:
        return math.isfinite(ev.value) and math.isfinite(ev.velocity) and math.isfinite(ev.timestamp)
    except TypeError:                 # None or a string from a hand-edited take
        return False
