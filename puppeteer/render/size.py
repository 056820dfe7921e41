"""Image sizes as a user writes them (``--size 1280x720``, a show's ``size = "800x800"``).

A module of its own so that reading a show file or checking a command's arguments does not
load the renderers (``render.offscreen`` re-exports it for its callers).
"""

from __future__ import annotations

import re

from puppeteer.errors import UserError

MAX_SIDE = 8192


def parse_size(text: str) -> tuple[int, int]:
    """'WxH' (e.g. '1280x720') -> (W, H); UserError naming the bad value otherwise."""
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", str(text))
    if not m or not (1 <= int(m.group(1)) <= MAX_SIDE and 1 <= int(m.group(2)) <= MAX_SIDE):
        raise UserError(f"bad image size {text!r}; expected WxH with sides 1..{MAX_SIDE}, e.g. 800x800")
    return int(m.group(1)), int(m.group(2))
