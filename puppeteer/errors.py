"""The one exception type for user mistakes.

Anything a user can get wrong (a muscle name, a level, a config file) raises UserError with a
single line that names the bad value and the valid choices. The CLI prints that line and exits
with status 2; everything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class UserError(Exception):
    """A mistake in the user's input, reported as one line, exit status 2."""


def closest(name: str, choices: Iterable[str], n: int = 3) -> list[str]:
    """The valid names nearest to a misspelt one, for 'did you mean' hints."""
    return difflib.get_close_matches(name, list(choices), n=n, cutoff=0.5)


def unknown_name(kind: str, name: str, choices: Iterable[str]) -> UserError:
    """Build the error for a name that is not one of ``choices``."""
    choices = sorted(choices)
    near = closest(name, choices)
    hint = f"; did you mean {', '.join(near)}?" if near else ";"
    listing = ", ".join(choices) if len(choices) <= 12 else ", ".join(choices[:12]) + f", ... ({len(choices)} in all)"
    return UserError(f"unknown {kind} {name!r}{hint} valid: {listing}")
