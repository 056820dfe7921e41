"""Open whatever the commands accept as a take: a take file or an OpenFace CSV (by extension).

``.csv`` files are read as OpenFace 2 output (``openface.py``); everything else must be a take
file (docs/takes.md), recognised by its header line, not its name.
"""

from __future__ import annotations

from pathlib import Path

from puppeteer.errors import UserError
from puppeteer.takes.take import Take


def load_any(path: Path | str, au_scale: str = "auto", head: str = "centre", face: int | None = None,
             min_confidence: float = 0.5) -> Take:
    path = Path(path)
    if not path.exists():
        raise UserError(f"no such take or OpenFace file: {path}")
    if path.suffix.lower() == ".csv":
        from puppeteer.takes.openface import load_openface  # noqa: PLC0415 - the OpenFace reader only for a .csv
        return load_openface(path, au_scale, head, face, min_confidence=min_confidence)
    if path.suffix.lower() in (".mid", ".midi"):
        raise UserError(f"{path} is a MIDI file: play it through a mapping with "
                        f"`puppeteer play {path.name} --mapping FILE`")
    from puppeteer.takes.reader import load_take  # noqa: PLC0415 - the take reader only for a take
    return load_take(path)
