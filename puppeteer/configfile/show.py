"""The show file's schema, and its one reader: every command that reads a show reads it here.

A show (format in docs/live.md) names the devices of a performance, their mappings, presets,
keys, the window and a take to play underneath. ``live`` builds its ``Show`` from what
``read_show`` returns (``puppeteer.app.show``), ``record`` its inputs (``puppeteer.takes.show``),
so both accept and refuse the same files with the same ``FILE:LINE:COL: key: what`` lines.

``SHOW`` is the whole schema, one entry per table; a new table (``[[output]]``) is one more
entry here and a reader of its ``Checked`` values where it is used. What only an upper layer
can judge (an input URL, an image size, a camera view, a take mode) is a named check in the
schema, passed in by the caller (``checks``) and placed at the key like any other error.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from puppeteer.configfile.reader import read
from puppeteer.configfile.schema import Check, Checked, Field, Section, check

EMPTY_HINT = "it needs at least one [[device]], mappings = [...] or a [take]"
MSAA = ("0", "1", "2", "4", "8", "16")
FOLDER = Section({"folder": Field("string")})

SHOW = Section({
    "title": Field("string"),
    "doc": Field("string"),
    "mappings": Field("strings"),               # extra mapping files, played with the devices'
    "preset_ease": Field("number", 0.0, 10.0),  # seconds a preset or neutral takes
    "window": Section({
        "size": Field("string", check="size"),
        "fullscreen": Field("boolean"),
        "monitor": Field("integer", 0, 64),
        "msaa": Field("integer", 0, 16, choices=MSAA),
        "aa": Field("string", check="aa"),           # an antialiasing mode (render/antialias.py)
        "scale": Field("number", 0.25, 1.0),         # the face's render scale
        "dynamic_scale": Field("boolean"),           # the render scale chosen frame by frame
        "vsync": Field("boolean"),
        "fps": Field("number", 1.0, 1000.0),
        "title": Field("string"),
        "view": Field("string", check="view"),
    }),
    "device": Section({
        "url": Field("string", check="url"),
        "mapping": Field("string"),               # a file near the show, a shipped one, or "none"
        "label": Field("string"),
    }, many=True, required=("url",), hint='url = "..." e.g. "sim:nanokontrol2", "midi:nanokontrol2"'),
    "presets": Section(entries=Section(entries=Field("number"))),   # [presets.<name>] target = level
    "keys": Section(entries=Field("string")),                        # "<key>" = "<action>"
    "overlay": Section({"visible": Field("boolean"), "panel": Field("boolean"), "help": Field("boolean")}),
    "gaze": Section({"follow_cursor": Field("boolean")}),
    "blink": Section({"auto": Field("boolean"), "seed": Field("integer", 0, 2**63 - 1)}),
    "learn": Section({"mapping": Field("string")}),
    "record": FOLDER,
    "screenshot": FOLDER,
    "take": Section({
        "path": Field("string"),
        "mode": Field("string", check="take_mode"),
        "loop": Field("boolean"),
        "speed": Field("number", check="take_speed"),
        "start": Field("number", 0.0, 1e7),
        "play": Field("boolean"),
        "release": Field("number", 0.0, 60.0),
    }, required=("path",), hint='path = "..." (a take file, an OpenFace or a Live Link Face .csv)'),
    "output": Section({
        "url": Field("string", check="output_url"),   # vmc:..., osc-out:... (puppeteer.bridge.urls)
    }, many=True, required=("url",), hint='url = "..." e.g. "vmc:127.0.0.1:39539", "osc-out:127.0.0.1:9001"'),
})


def read_show(path: Path | str, checks: Mapping[str, Check] | None = None) -> Checked:
    """Read and check a show file against ``SHOW``; ConfigError (one line) for the first problem.

    ``checks`` are the upper layers' checks by name (``url``, ``size``, ``view``, ``take_mode``,
    ``take_speed``, ``output_url``); each gets the value and returns it (converted) or raises UserError."""
    doc = read(Path(path), "show file", EMPTY_HINT)
    shown = check(doc.root, SHOW, checks)
    presets = shown.get("presets")
    if not (shown.get("device") or "mappings" in shown or (presets and presets.values) or "take" in shown):
        raise doc.root.error(None, "the show has no [[device]], no mappings, no presets and no [take]: "
                                   "nothing to perform with")
    return shown


def section(shown: Checked, name: str) -> Checked:
    """The checked table ``name`` of a show (an empty one when the file has none)."""
    value = shown.get(name)
    return value if value is not None else Checked(shown.table.table(name, {}), {})
