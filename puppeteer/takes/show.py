"""What ``puppeteer record`` needs of a show file: its devices, mappings, frame rate, take folder.

The show file format is the live app's (docs/live.md)::

    mappings = ["extra.toml"]        # played with the devices' own mappings
    [window]
    fps = 60
    [[device]]
    url = "midi:nanokontrol2"        # any input URL
    mapping = "my-rig.toml"          # default: the profile's default mapping; "none" for none
    [record]
    folder = "takes"

When the live app's own loader (``puppeteer.app.show``) is installed it reads the file, with its
full validation; otherwise this reader takes the keys above and leaves the live app's other
tables (presets, keys, overlay, ...) alone. Relative paths are relative to the show file; a
mapping name that is not a file there is taken from configs/mappings/. Mistakes are one line.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from puppeteer import resources
from puppeteer.errors import UserError

TOP = ("title", "preset_ease", "mappings", "window", "device", "presets", "keys", "overlay", "gaze", "learn",
       "record", "screenshot")


@dataclass(frozen=True)
class ShowInputs:
    path: Path | None
    inputs: tuple[str, ...]
    mappings: tuple[Path, ...]           # each device's mapping (or its profile's), then the extras
    fps: float = 60.0
    record_folder: Path = Path("takes")
    defaults: tuple[str, ...] = field(default=())   # device URLs whose profile mapping applies


def find_mapping(name: str | Path, near: Path | None = None) -> Path:
    """A mapping file by path, relative to ``near`` (the show's folder) or in configs/mappings/."""
    candidates = ([near / name] if near is not None else []) + [Path(name), resources.config_path("mappings", str(name))]
    for path in candidates:
        if path.is_file():
            return path
    raise UserError(f"mapping file {str(name)!r} not found (looked in "
                    f"{', '.join(dict.fromkeys(str(c.parent) for c in candidates))})")


def load_show(path: Path | str) -> ShowInputs:
    path = Path(path)
    try:
        from puppeteer.app.show import load_show as live_load_show
    except ModuleNotFoundError:
        return _read(path)
    show = live_load_show(path)
    return ShowInputs(path, tuple(d.url for d in show.devices), tuple(show.mapping_files()),
                      float(show.fps or 60.0), Path(show.record_folder))


def _read(path: Path) -> ShowInputs:
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except OSError as exc:
        raise UserError(f"cannot read show file {path}: {exc.strerror or exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: {exc}") from None
    unknown = sorted(set(data) - set(TOP))
    if unknown:
        raise UserError(f"{path}: unknown key {unknown[0]!r}; valid: {', '.join(TOP)}")
    near = path.parent
    urls, mappings, defaults = [], [], []
    devices = data.get("device", [])
    if not isinstance(devices, list):
        raise UserError(f"{path}: [[device]] must be an array of tables")
    for i, dev in enumerate(devices, 1):
        url = dev.get("url") if isinstance(dev, dict) else None
        if not isinstance(url, str) or not url:
            raise UserError(f"{path}: device {i} has no url (e.g. url = \"midi:nanokontrol2\")")
        urls.append(url)
        mapping = dev.get("mapping")
        if mapping is None:
            defaults.append(url)
        elif mapping != "none":
            mappings.append(find_mapping(str(mapping), near))
    extra = data.get("mappings", [])
    if isinstance(extra, str):
        extra = [extra]
    if not isinstance(extra, list) or not all(isinstance(m, str) for m in extra):
        raise UserError(f"{path}: mappings must be a list of file names")
    mappings += [find_mapping(m, near) for m in extra]
    fps = data.get("window", {}).get("fps", 60.0)
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not 1 <= fps <= 1000:
        raise UserError(f"{path}: [window] fps must be a number from 1 to 1000, got {fps!r}")
    folder = Path(data.get("record", {}).get("folder", "takes"))
    return ShowInputs(path, tuple(urls), tuple(mappings), float(fps),
                      folder if folder.is_absolute() else near / folder, tuple(defaults))
