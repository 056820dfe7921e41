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

This reader takes the keys above and leaves the live app's other tables (presets, keys,
overlay, ...) alone (the takes package does not import the live app). Relative paths are relative to the show file; a
mapping name that is not a file there is taken from configs/mappings/. Mistakes are one line.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from puppeteer import configfile, resources
from puppeteer.errors import UserError

TOP = ("title", "doc", "preset_ease", "mappings", "window", "device", "presets", "keys", "overlay", "gaze",
       "blink", "learn", "record", "screenshot")     # the live app's (puppeteer.app.show.TOP)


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
    return _read(Path(path))


def _find(table: configfile.Table, key: str, name: str, near: Path) -> Path:
    """``find_mapping``, its error placed at the show file's key."""
    try:
        return find_mapping(name, near)
    except UserError as exc:
        raise table.error(key, str(exc)) from None


def _read(path: Path) -> ShowInputs:
    top = configfile.read(path, "show file", "it needs at least one [[device]] or mappings = [...]").root
    top.check_keys(TOP)                  # the live app's tables this reader does not use are left alone
    near = path.parent
    urls, mappings, defaults = [], [], []
    for dev in top.array("device"):
        dev.check_keys(("url", "mapping", "label"), required=("url",))
        url = dev.string("url")
        if not url:
            raise dev.error("url", "a device needs a url (e.g. url = \"midi:nanokontrol2\")")
        urls.append(url)
        mapping = dev.string("mapping", None)
        if mapping is None:
            defaults.append(url)
        elif mapping != "none":
            mappings.append(_find(dev, "mapping", mapping, near))
    extra = [top.raw("mappings")] if isinstance(top.raw("mappings", []), str) else top.strings("mappings", [])
    mappings += [_find(top, "mappings", m, near) for m in extra]
    fps = top.table("window", {}).number("fps", 1.0, 1000.0, 60.0)
    folder = Path(top.table("record", {}).string("folder", "takes")).expanduser()
    return ShowInputs(path, tuple(urls), tuple(mappings), float(fps),
                      folder if folder.is_absolute() else near / folder, tuple(defaults))
