"""Open whatever the commands accept as a take: a take file, an OpenFace or a Live Link Face CSV.

A ``.csv`` file is told apart by its columns: Live Link Face's ``Timecode`` and
``BlendShapeCount`` (``livelink.py``), else OpenFace 2 output (``openface.py``, which says what it
expected when neither fits); everything else must be a take file (docs/takes.md), recognised by
its header line, not its name.
"""

from __future__ import annotations

from pathlib import Path

from puppeteer.errors import UserError
from puppeteer.takes.livelink import header_of, is_livelink, load_livelink
from puppeteer.takes.take import Take


def load_any(path: Path | str, au_scale: str = "auto", head: str = "centre", face: int | None = None,
             min_confidence: float = 0.5, rig=None) -> Take:
    """The take in ``path``; ``rig``: the face a Live Link Face CSV's shapes are shown on."""
    path = Path(path)
    if not path.exists():
        raise UserError(f"no such take, OpenFace or Live Link Face file: {path}")
    if path.suffix.lower() == ".csv":
        if is_livelink(header_of(path)):
            return load_livelink(path, rig=rig)
        from puppeteer.takes.openface import load_openface  # noqa: PLC0415 - the OpenFace reader only for a .csv
        return load_openface(path, au_scale, head, face, min_confidence=min_confidence)
    if path.suffix.lower() in (".mid", ".midi"):
        raise UserError(f"{path} is a MIDI file: play it through a mapping with "
                        f"`puppeteer play {path.name} --mapping FILE`")
    from puppeteer.takes.reader import load_take  # noqa: PLC0415 - the take reader only for a take
    return load_take(path)
