"""Which mido backend to use, whether MIDI works at all here, and the ports it sees.

The real path is mido with python-rtmidi. On Linux rtmidi's ALSA API needs the sequencer device
/dev/snd/seq; without it rtmidi raises and ALSA's C library prints its own complaint to stderr
before Python sees anything. So the sequencer is checked for first, and a missing MIDI subsystem
becomes the one line ``NO_ALSA`` ("MIDI: no ALSA sequencer (/dev/snd/seq missing); MIDI devices
unavailable", raised as MidiUnavailable) that callers show once, while
everything that does not need MIDI keeps working. Any other backend failure is turned into one
line too. ``MIDO_BACKEND`` selects another backend as in mido (e.g. the simulated one, or
``mido.backends.rtmidi/UNIX_JACK`` for JACK, which needs no ALSA sequencer).
"""

from __future__ import annotations

import os
import sys
from functools import lru_cache

import mido

RTMIDI = "mido.backends.rtmidi"
SIM = "puppeteer.inputs.midi.simbackend"
ALSA_SEQ = "/dev/snd/seq"
NO_ALSA = "MIDI: no ALSA sequencer ({path} missing); MIDI devices unavailable"


class MidiUnavailable(Exception):
    """No MIDI here; ``str(exc)`` is the one line to show the user."""


def default_name() -> str:
    return os.environ.get("MIDO_BACKEND", RTMIDI)


def get(name: str | None = None) -> mido.Backend:
    """The mido Backend object for ``name``, or for ``MIDO_BACKEND`` as it is now (loaded lazily
    by mido on first use). The name is resolved before the cache, so a ``MIDO_BACKEND`` set after
    a first call is obeyed rather than the backend that call found."""
    return _backend(name or default_name())


@lru_cache(maxsize=None)
def _backend(name: str) -> mido.Backend:
    return mido.Backend(name, use_environ=False)


def problem(name: str | None = None) -> str | None:
    """The one-line reason this backend cannot work here, without touching it, or None."""
    backend = get(name)
    uses_alsa = backend.name == RTMIDI and (backend.api in (None, "LINUX_ALSA"))
    if uses_alsa and sys.platform.startswith("linux") and not os.path.exists(ALSA_SEQ):
        return NO_ALSA.format(path=ALSA_SEQ)
    return None


def _call(name: str | None, what: str, fn):
    reason = problem(name)
    if reason:
        raise MidiUnavailable(reason)
    backend = get(name)
    try:
        return fn(backend)
    except (OSError, RuntimeError, ImportError, ValueError) as exc:
        # rtmidi's errors derive from OSError/RuntimeError; a broken backend module from ImportError
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise MidiUnavailable(f"MIDI: {what} failed ({backend.name}): {first}") from exc


def input_names(name: str | None = None) -> list[str]:
    return _call(name, "listing inputs", lambda b: list(b.get_input_names()))


def output_names(name: str | None = None) -> list[str]:
    return _call(name, "listing outputs", lambda b: list(b.get_output_names()))


def open_input(port: str, callback, name: str | None = None):
    return _call(name, f"opening input {port!r}", lambda b: b.open_input(port, callback=callback))


def open_output(port: str, name: str | None = None):
    return _call(name, f"opening output {port!r}", lambda b: b.open_output(port))


def port_list(name: str | None = None) -> str:
    """'MIDI ports here: ...' for an error line that names a port which is not there."""
    try:
        names = sorted(set(input_names(name)) | set(output_names(name)))
    except MidiUnavailable as exc:
        return str(exc)
    return f"MIDI ports here: {', '.join(names)}" if names else "no MIDI ports here"
