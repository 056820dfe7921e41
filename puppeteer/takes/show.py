"""What ``puppeteer record`` needs of a show file: its devices, mappings, frame rate, take folder.

The show file format is the live app's (docs/live.md) and so is the reader: both read through
``puppeteer.configfile.show.read_show`` with the checks of ``show_checks`` (input URLs, image
sizes, views, take modes and speeds), so a file ``live`` refuses is refused here with the same
line. The keys used here::

    mappings = ["extra.toml"]        # played with the devices' own mappings
    [window]
    fps = 60
    [[device]]
    url = "midi:nanokontrol2"        # any input URL
    mapping = "my-rig.toml"          # default: the profile's default mapping; "none" for none
    [record]
    folder = "takes"

Relative paths are relative to the show file; a mapping name that is not a file there is taken
from configs/mappings/ (``show_mapping``). A device that nothing maps gets its one line
(``puppeteer.inputs.resolve.no_mapping_line``) in ``unmapped``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from puppeteer import resources
from puppeteer.configfile.show import read_show, section
from puppeteer.errors import UserError, unknown_name
from puppeteer.inputs.resolve import no_mapping_line, resolve


@dataclass(frozen=True)
class ShowInputs:
    path: Path | None
    inputs: tuple[str, ...]
    mappings: tuple[Path, ...]           # each device's mapping (or its profile's), then the extras
    fps: float = 60.0
    record_folder: Path = Path("takes")
    unmapped: tuple[str, ...] = ()       # one line per device that nothing maps


def show_checks() -> dict:
    """The show schema's named checks (``puppeteer.configfile.show``), from the layers that
    know the answers; ``url`` gives (url, Resolved)."""
    from puppeteer.render.camera import VIEWS  # noqa: PLC0415 - the checks' layers only when a show file is read
    from puppeteer.render.size import parse_size  # noqa: PLC0415 - the checks' layers only when a show file is read
    from puppeteer.takes.player import MODES  # noqa: PLC0415 - the checks' layers only when a show file is read
    from puppeteer.takes.transport import Transport  # noqa: PLC0415 - the checks' layers only when a show file is read

    def choice(kind: str, names):
        def checked(value: str) -> str:
            if value not in names:
                raise unknown_name(kind, value, names)
            return value
        return checked

    def speed(value: float) -> float:
        if not Transport.MIN_SPEED <= value <= Transport.MAX_SPEED:
            raise UserError(f"speed {value:g} is out of range {Transport.MIN_SPEED:g}..{Transport.MAX_SPEED:g}")
        return value

    return {"url": lambda url: (url, resolve(url)), "size": parse_size, "view": choice("view", VIEWS),
            "take_mode": choice("take mode", MODES), "take_speed": speed}


def show_mapping(name: str, base: Path) -> Path:
    """A mapping path from a show: relative to the show's folder, else a shipped default (the
    path may not exist: the caller says so at the key)."""
    path = Path(name).expanduser()
    if not path.is_absolute():
        local = base / path
        if local.exists() or path.parent != Path("."):
            return local
        shipped = resources.config_path("mappings", name)
        return shipped if shipped.exists() else local
    return path


def find_mapping(name: str | Path) -> Path:
    """A mapping file named on the command line: by path, else in configs/mappings/."""
    candidates = [Path(name), resources.config_path("mappings", str(name))]
    for path in candidates:
        if path.is_file():
            return path
    raise UserError(f"mapping file {str(name)!r} not found (looked in "
                    f"{', '.join(dict.fromkeys(str(c.parent) for c in candidates))})")


def existing(table, key: str, path: Path) -> Path:
    if not path.exists():
        raise table.error(key, f"mapping file {str(path)!r} does not exist")
    return path


def load_show(path: Path | str) -> ShowInputs:
    path = Path(path)
    shown = read_show(path, show_checks())
    near = path.parent
    extras = [existing(shown, "mappings", show_mapping(m, near)) for m in shown.get("mappings", [])]
    urls, mappings, unmapped = [], [], []
    for dev in shown.get("device", []):
        url, device = dev["url"]
        urls.append(url)
        name = dev.get("mapping")
        if name == "none":
            continue
        mapping = existing(dev, "mapping", show_mapping(name, near)) if name is not None else device.mapping
        if mapping is not None:
            mappings.append(mapping)
        elif not extras:
            unmapped.append(no_mapping_line(device, f'add mapping = "FILE.toml" to its [[device]] in {path.name} '
                                                    f'or run with --mapping FILE'))
    fps = section(shown, "window").get("fps", 60.0)
    folder = Path(section(shown, "record").get("folder", "takes")).expanduser()
    return ShowInputs(path, tuple(urls), tuple(dict.fromkeys(mappings + extras)), float(fps),
                      folder if folder.is_absolute() else near / folder, tuple(unmapped))
