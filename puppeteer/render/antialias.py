"""Antialiasing modes by name: how many MSAA samples a frame is drawn with, and whether FXAA follows.

``msaa4`` is what the live window draws; ``fxaa`` (no samples, then FXAA 3.11) is the export's
default: on this machine's llvmpipe it takes about half the CPU time of ``msaa4`` per frame with
edges a viewer cannot tell apart at 1280x720 (docs/takes.md, docs/export-antialiasing.png).
"""

from __future__ import annotations

from dataclasses import dataclass

from puppeteer.errors import UserError, unknown_name


@dataclass(frozen=True)
class Antialias:
    name: str
    samples: int    # MSAA samples per pixel (0: none)
    fxaa: bool      # FXAA pass over the finished frame


MODES = {mode.name: mode for mode in (
    Antialias("fxaa", 0, True),
    Antialias("msaa2-fxaa", 2, True),
    Antialias("msaa2", 2, False),
    Antialias("msaa4", 4, False),
    Antialias("msaa8", 8, False),
    Antialias("none", 0, False),
)}
EXPORT_DEFAULT = "fxaa"


def antialias(name: str) -> Antialias:
    """The mode called ``name`` (one of MODES); UserError naming the valid ones otherwise."""
    mode = MODES.get(str(name).strip().lower())
    if mode is None:
        raise unknown_name("--aa mode", str(name), MODES)
    return mode


def from_samples(samples: int) -> Antialias:
    """The MSAA mode of a ``--samples N`` count (0 or 1: none)."""
    if samples in (0, 1):
        return MODES["none"]
    mode = MODES.get(f"msaa{samples}")
    if mode is None:
        counts = [str(m.samples) for m in MODES.values() if not m.fxaa]
        raise UserError(f"unsupported --samples {samples}; valid: {', '.join(sorted(set(counts), key=int))}")
    return mode
