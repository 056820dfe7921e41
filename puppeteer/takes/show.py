"""The parts of a show config that recording needs: which inputs to open and which mappings to play.

A show file is TOML::

    inputs = ["midi:nanoKONTROL2", "sim:sliders?pattern=sweep"]
    mappings = ["nanokontrol2.toml"]      # relative to the show file, or in configs/mappings/
    fps = 60

Every mistake is one line naming the file and the key. The live app reads the same keys.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from puppeteer import resources
from puppeteer.errors import UserError

KEYS = ("inputs", "mappings", "fps", "title")


@dataclass(frozen=True)
class Show:
    path: Path | None
    inputs: tuple[str, ...]
    mappings: tuple[Path, ...]
    fps: float = 60.0


def find_mapping(name: str | Path, near: Path | None = None) -> Path:
    """A mapping file by path, relative to ``near`` (the show's folder) or in configs/mappings/."""
    candidates = [Path(name)]
    if near is not None:
        candidates.insert(0, near / name)
    candidates.append(resources.config_path("mappings", str(name)))
    for path in candidates:
        if path.is_file():
            return path
    raise UserError(f"mapping file {str(name)!r} not found (looked in {', '.join(str(c.parent) for c in candidates)})")


def load_show(path: Path | str) -> Show:
    path = Path(path)
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except OSError as exc:
        raise UserError(f"cannot read show config {path}: {exc.strerror or exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: {exc}") from None
    unknown = sorted(set(data) - set(KEYS))
    if unknown:
        raise UserError(f"{path}: unknown key {unknown[0]!r}; valid: {', '.join(KEYS)}")
    inputs = _strings(data.get("inputs", []), "inputs", path)
    mappings = tuple(find_mapping(m, path.parent) for m in _strings(data.get("mappings", []), "mappings", path))
    fps = data.get("fps", 60.0)
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not 1 <= fps <= 1000:
        raise UserError(f"{path}: fps must be a number from 1 to 1000, got {fps!r}")
    return Show(path, inputs, mappings, float(fps))


def _strings(value, key: str, path: Path) -> tuple[str, ...]:
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise UserError(f"{path}: {key} must be a list of strings, got {value!r}")
    return tuple(value)
