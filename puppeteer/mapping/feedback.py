"""Feedback: show the face's state on controllers with LED rings, button LEDs or motor faders.

For every binding with ``feedback = true`` the engine works out where the control would have to
be to produce the target's current value (the inverse of the binding's shape) and asks each
attached source that has a matching, connected device to show it. So after a preset, a take or
a click on the panel, the hardware follows the face. Rules that keep it quiet and safe:

- at most ``rate`` updates per second per binding, and only when the shown value changes (at
  7-bit resolution);
- never while the hand is on the control (``hands_off`` seconds after its last event), so a motor
  fader does not fight the performer while the smoothed face catches up;
- a device that (re)appears gets the current value at once.
Sources queue the messages and send them from their own thread; nothing here blocks a frame.
"""

from __future__ import annotations

from puppeteer.inputs.select import selects
from puppeteer.inputs.source import InputSource


class Feedback:
    rate = 30.0
    hands_off = 0.3
    refresh = 0.5

    def __init__(self, engine) -> None:
        self.engine = engine
        self.sent = 0
        self.reset()

    def reset(self) -> None:
        self._shown: dict[int, int] = {}
        self._ref: dict[int, float] = {}
        self._routes: dict[int, list[tuple[InputSource, str]]] = {}
        self._next = 0.0
        self._next_refresh = 0.0

    def update(self, now: float) -> None:
        engine = self.engine
        if now < self._next or not engine.sources:
            return
        self._next = now + 1.0 / self.rate
        bindings = [b for b in engine.bindings if b.spec["feedback"] and b.targets]
        if not bindings:
            return
        if now >= self._next_refresh:
            self._next_refresh = now + self.refresh
            self._refresh_routes(bindings)
        for b in bindings:
            routes = self._routes.get(b.id)
            if not routes or now - b.last_event < self.hands_off:
                continue
            ref = b.reference(engine.state)
            if self._ref.get(b.id) == ref and b.id in self._shown:
                continue
            self._ref[b.id] = ref
            shown = round(b.display(engine.state) * 127)
            if self._shown.get(b.id) == shown:
                continue
            self._shown[b.id] = shown
            if b.last_input is not None and round(b.last_input * 127) == shown:
                continue  # the control already stands there
            for source, device in routes:
                if source.send_feedback(device, b.spec.address, shown / 127.0):
                    self.sent += 1

    def _refresh_routes(self, bindings) -> None:
        for b in bindings:
            routes = []
            for source in self.engine.sources:
                for device, status in source.device_status().items():
                    if status == "connected" and selects(b.spec.device, device):
                        routes.append((source, device))
            if routes != self._routes.get(b.id):
                self._shown.pop(b.id, None)  # a new or returning device needs the value again
                self._ref.pop(b.id, None)
            self._routes[b.id] = routes
