"""Find the data folders (shaders/, configs/, devices/) in a checkout and in an installed wheel.

In a checkout they sit at the top of the repository, beside the package. A wheel carries them
inside the package as ``puppeteer/_resources/<name>`` (see ``pyproject.toml``). Every other
module asks this one, so no code guesses paths of its own.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
FOLDERS = ("shaders", "configs", "devices")


@cache
def folder(name: str) -> Path:
    """Return the directory holding the data folder ``name`` (one of FOLDERS)."""
    if name not in FOLDERS:
        raise ValueError(f"unknown data folder {name!r}; valid: {', '.join(FOLDERS)}")
    for candidate in (_PACKAGE / "_resources" / name, _PACKAGE.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"data folder {name!r} not found beside or inside {_PACKAGE}")


def shader(filename: str) -> str:
    """Source text of a GLSL file in shaders/."""
    return (folder("shaders") / filename).read_text(encoding="utf-8")


def config_path(*parts: str) -> Path:
    """Path of a file in configs/ (it need not exist)."""
    return folder("configs").joinpath(*parts)


def device_path(*parts: str) -> Path:
    """Path of a file in devices/ (it need not exist)."""
    return folder("devices").joinpath(*parts)
