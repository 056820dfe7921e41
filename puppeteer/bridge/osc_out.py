"""The face as OSC: every face control and every ARKit shape at its own address, each frame.

The address space mirrors the OSC input's (docs/osc.md), so one puppeteer's ``osc-out:`` can
drive another's ``osc:`` directly, and a patch (Max, Pure Data, TouchDesigner, Open Stage
Control) reads the same names it would send:

- ``/puppeteer/muscle/<name> f``: each vector muscle (``configs/face/muscles.toml``);
- ``/puppeteer/control/<name> f``: each other control (``configs/face/controls.toml``: jaw_open,
  the lids, blink, head_yaw/pitch/roll in -1..1), except gaze;
- ``/puppeteer/gaze/x f``, ``/puppeteer/gaze/y f``: gaze_x, gaze_y in -1..1 (the input's signed
  gaze addresses; its ``/puppeteer/control/`` reads 0..1);
- ``/puppeteer/arkit/<shape> f``: each of ARKit's 52 weights (``face/arkit.py``).

Control levels are the face as drawn: after the expression layer (emotions and action units
resolved into controls), so a receiver sees what the face shows rather than the recipe.
All in one bundle per sent frame (one datagram of about 4 kB), on a non-blocking socket.
"""

from __future__ import annotations

import numpy as np

from puppeteer.bridge import osc_encode as osc
from puppeteer.bridge.pacing import Pacing
from puppeteer.bridge.sender import Say, UdpSender
from puppeteer.bridge.urls import OutputSpec
from puppeteer.face.arkit import ArkitTable

SIGNED = {"gaze_x": "/puppeteer/gaze/x", "gaze_y": "/puppeteer/gaze/y"}   # the input's -1..1 addresses


def control_address(kind: str, name: str) -> str:
    if name in SIGNED:
        return SIGNED[name]
    return f"/puppeteer/{'muscle' if kind == 'vector' else 'control'}/{name}"


class OscOutput:
    """A frame hook sending each frame's controls and ARKit weights to ``spec``'s host and port."""

    def __init__(self, spec: OutputSpec, table: ArkitTable, say: Say | None = None,
                 sender: UdpSender | None = None) -> None:
        self.spec = spec
        self.table = table
        self.sender = sender or UdpSender(spec.host, spec.port, f"output {spec.url}", say)
        self.pacing = Pacing(spec.rate)
        controls = [osc.Message(control_address(c.kind, c.name), (), "f") for c in table.space.controls]
        shapes = [osc.Message(f"/puppeteer/arkit/{name}", (), "f") for name in table.names]
        self.template = osc.BundleTemplate(controls + shapes)
        self._values = np.zeros(self.template.n)
        self._n_controls = len(controls)
        self.bundles = 0

    def encode(self, state) -> bytes:
        levels = self.table._layer(state.space).resolve(state) \
            if state.expressions or state.action_units else state.levels
        weights = self.table.weights_of_levels(levels) if state.space is self.table.space \
            else self.table.weights(state)
        self._values[:self._n_controls] = levels
        self._values[self._n_controls:] = weights
        return self.template.encode(self._values)

    def on_frame(self, frame) -> None:
        if not self.pacing.due(frame.time):
            return
        self.sender.send(self.encode(frame.state))
        self.bundles += 1

    def close(self) -> None:
        self.sender.close()
