"""The face to VMC protocol avatars (VSeeFace, Warudo, VNyan, VMagicMirror, EVMC4U, VMC4UE).

One OSC bundle per sent frame, in the VMC protocol's Performer -> Marionette messages
(protocol.vmc.info, marionette spec):

- ``/VMC/Ext/OK 1`` (a model is loaded) and ``/VMC/Ext/T <seconds>`` (the sender's clock);
- ``/VMC/Ext/Blend/Val <name> <weight>`` for each of ARKit's 52 shapes under the names "perfect
  sync" avatars carry (``eyeBlinkLeft``, ``jawOpen``, ...; ``face/arkit.py``), then with
  ``presets=1`` the VRM 0.x presets (Blink, A, I, U, E, O, Joy, Angry, Sorrow, Fun, ...) from
  the same weights;
- ``/VMC/Ext/Bone/Pos Head px py pz qx qy qz qw``: the head controls as the head bone's local
  rotation in Unity's axes (left-handed, y up, the avatar facing +z, so its left is -x):
  head_yaw (+ subject's left) turns about -y, head_pitch (+ up) about -x, head_roll (+ top to
  the subject's left) about +z, composed as Unity's ``Quaternion.Euler`` does (z, then x,
  then y). The position is the head's usual offset above the neck of a VRM humanoid
  (``HEAD_OFFSET``), for receivers that apply bone positions too;
- ``/VMC/Ext/Blend/Apply``: the receiver applies the values just sent, all at once.

The bundle is one datagram of about 2.5 kB, built from precomputed message prefixes
(``osc_encode.py``) and sent on a non-blocking socket (``sender.py``).
"""

from __future__ import annotations

import math

import numpy as np

from puppeteer.bridge import osc_encode as osc
from puppeteer.bridge.pacing import Pacing
from puppeteer.bridge.sender import Say, UdpSender
from puppeteer.bridge.urls import OutputSpec
from puppeteer.face.arkit import ArkitTable

HEAD_OFFSET = (0.0, 0.1, 0.0)     # metres above the neck bone: a typical VRM humanoid's


def head_quaternion(yaw: float, pitch: float, roll: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) in Unity's axes for head yaw/pitch/roll in radians (signs: module doc).

    Unity's ``Quaternion.Euler(x, y, z)`` is ``qy * qx * qz``; here x = -pitch, y = -yaw,
    z = roll, multiplied out (Hamilton products of single-axis rotations)."""
    sy, cy = math.sin(-yaw / 2), math.cos(-yaw / 2)
    sx, cx = math.sin(-pitch / 2), math.cos(-pitch / 2)
    sz, cz = math.sin(roll / 2), math.cos(roll / 2)
    # qy * qx = (cy sx, sy cx, -sy sx, cy cx)
    ax, ay, az, aw = cy * sx, sy * cx, -sy * sx, cy * cx
    # (qy qx) * qz, qz = (0, 0, sz, cz)
    return (ax * cz + ay * sz, ay * cz - ax * sz, aw * sz + az * cz, aw * cz - az * sz)


class VmcOutput:
    """A frame hook sending each frame's face as a VMC bundle to ``spec``'s host and port."""

    def __init__(self, spec: OutputSpec, table: ArkitTable, head_range: float, say: Say | None = None,
                 sender: UdpSender | None = None) -> None:
        self.spec = spec
        self.table = table
        self.head_range = head_range
        self.presets = spec.presets and bool(table.presets)
        self.sender = sender or UdpSender(spec.host, spec.port, f"output {spec.url}", say)
        self.pacing = Pacing(spec.rate)
        names = list(table.names) + (list(table.presets) if self.presets else [])
        self.template = osc.BundleTemplate(
            [osc.Message("/VMC/Ext/OK", (), "i").encode(1), osc.Message("/VMC/Ext/T", (), "f")]
            + [osc.Message("/VMC/Ext/Blend/Val", (name,), "f") for name in names]
            + [osc.Message("/VMC/Ext/Bone/Pos", ("Head",), "fffffff"), osc.Message("/VMC/Ext/Blend/Apply").encode()])
        self._values = np.zeros(self.template.n)
        self._values[-7:-4] = HEAD_OFFSET
        self._shapes = slice(1, 1 + len(table.names))
        self._presets = slice(self._shapes.stop, self._shapes.stop + (len(table.presets) if self.presets else 0))
        self.bundles = 0

    def encode(self, state, time: float) -> bytes:
        """The bundle for a face state at loop time ``time`` (seconds)."""
        values = self._values
        weights = self.table.weights(state)
        values[0] = time
        values[self._shapes] = weights
        if self.presets:
            values[self._presets] = self.table.preset_weights(weights)
        values[-4:] = head_quaternion(*self.table.head_pose(state.levels, self.head_range))
        return self.template.encode(values)

    def on_frame(self, frame) -> None:
        if not self.pacing.due(frame.time):
            return
        self.sender.send(self.encode(frame.state, frame.time))
        self.bundles += 1

    def close(self) -> None:
        self.sender.close()
