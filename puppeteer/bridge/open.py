"""Open an output URL as a frame hook: the one place that knows which URL scheme is which sender."""

from __future__ import annotations

from puppeteer.bridge.osc_out import OscOutput
from puppeteer.bridge.sender import Say
from puppeteer.bridge.urls import OutputSpec, parse_output
from puppeteer.bridge.vmc import VmcOutput
from puppeteer.face.arkit import arkit_table
from puppeteer.face.controls import ControlSpace
from puppeteer.render.head_pose import HEAD_RANGE


def open_output(url: str | OutputSpec, space: ControlSpace, rig=None, say: Say | None = None):
    """A VmcOutput or OscOutput for ``url`` over faces of ``space`` (shown on ``rig`` if given).

    ``say(text, level)`` hears the sender's one-time notes (nothing listening, buffer full).
    """
    spec = url if isinstance(url, OutputSpec) else parse_output(url)
    table = arkit_table(space, rig)
    if spec.scheme == "vmc":
        return VmcOutput(spec, table, HEAD_RANGE, say)
    return OscOutput(spec, table, say)
