"""The show file: which devices a performance uses, their mappings, presets, keys and the window.

A show is a TOML file (format in ``docs/live.md``), read against the one show schema by the one
reader (``puppeteer.configfile.show``, which ``record`` uses too); ``load_show`` then checks what
only the live app can judge (preset targets, key bindings, files that must exist) and fails with
one line, ``file:line:col: key: what is wrong``, with the valid choices for names. The live app
hot-reloads it: a show that fails to load leaves the running one in place (see ``live.py``).
Relative paths are relative to the show file; a mapping name that is not a file there is looked
up in ``configs/mappings/`` (so ``mapping = "nanokontrol2.toml"`` means the shipped default). A
device without ``mapping`` gets the default mapping of the profile its URL resolves to
(``puppeteer.inputs.resolve``); one that nothing maps carries its one line (``unmapped``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from puppeteer.configfile.show import read_show, section
from puppeteer.errors import UserError
from puppeteer.face.controls import ControlSpace
from puppeteer.render.scale import AUTO
from puppeteer.inputs.resolve import no_mapping_line
from puppeteer.takes.show import show_checks, show_mapping


@dataclass(frozen=True)
class DeviceSpec:
    url: str
    mapping: Path | None          # None: no mapping of its own
    label: str
    unmapped: str | None = None   # the one line to tell when nothing maps this device


@dataclass(frozen=True)
class TakeSpec:
    """The show's ``[take]``: a take (or an OpenFace or Live Link Face .csv) playing underneath live input.

    ``mode`` says who wins per control (``puppeteer.takes.player``): ``override`` (a control
    the performer moves is live until it rests for ``release`` seconds), ``add`` (the take's
    offset from rest is added to the live value, clipped to the range) or ``take`` (the take
    writes everything it has)."""

    path: Path
    mode: str = "override"
    loop: bool = True
    speed: float = 1.0
    start: float = 0.0
    play: bool = True             # playing from the first frame (else paused until play)
    release: float = 0.5


@dataclass(frozen=True)
class Show:
    """A validated show file (or the auto-detected stand-in for one, with ``path`` None)."""

    path: Path | None
    title: str = "puppeteer live"
    size: tuple[int, int] = (1280, 720)
    fullscreen: bool = False
    monitor: int = 0
    msaa: int | None = None       # MSAA samples by count (``msaa = 4``): the mode ``msaaN``, over ``aa``
    aa: str = "fxaa"              # antialiasing mode (render/antialias.py): FXAA unless the show says
    scale: float | str = 1.0      # the face's render scale (0.25..1), or "auto": dynamic resolution
    vsync: bool = True
    fps: float | None = None
    view: str = "front"
    devices: tuple[DeviceSpec, ...] = ()
    mappings: tuple[Path, ...] = ()           # extra mapping files played with the devices'
    presets: dict[str, dict[str, float]] = field(default_factory=dict)
    keys: dict[str, str] = field(default_factory=dict)
    overlay: bool = True
    panel: bool = False
    help: bool = False
    follow_cursor: bool = False
    preset_ease: float = 0.3                  # seconds a preset or neutral takes
    auto_blink: bool = True                   # automatic blinking (where the face has it)
    blink_seed: int = 0
    learn_mapping: Path | None = None
    record_folder: Path = Path("takes")
    screenshot_folder: Path = Path(".")
    take: TakeSpec | None = None
    outputs: tuple = ()                       # OutputSpecs (puppeteer.bridge.urls): [[output]], --output

    @property
    def antialias(self):
        """The antialiasing mode drawn with: ``msaa = N`` when given, else ``aa``."""
        from puppeteer.render.antialias import antialias, from_samples
        return from_samples(self.msaa) if self.msaa is not None else antialias(self.aa)

    def mapping_files(self) -> tuple[Path, ...]:
        """Every mapping file the show plays, each once, devices' first."""
        seen: list[Path] = []
        for p in [d.mapping for d in self.devices if d.mapping is not None] + list(self.mappings):
            if p not in seen:
                seen.append(p)
        return tuple(seen)


def _take(table, base: Path) -> TakeSpec:
    path = base / Path(table["path"]).expanduser()
    if not path.is_file():
        raise table.error("path", f"take file {str(path)!r} does not exist")
    return TakeSpec(path, **{key: table[key] for key in ("mode", "loop", "speed", "start", "play", "release")
                             if key in table})


def _presets(presets, space: ControlSpace) -> dict[str, dict[str, float]]:
    out = {}
    for name, levels in presets.items():
        checked = {}
        for target, level in levels.items():
            try:
                space.check_target(target)
            except UserError as exc:
                raise levels.error(target, f"preset {name!r}: {exc}") from None
            low, high = (space.control(target).low, space.control(target).high) if ":" not in target else (0.0, 1.0)
            if not low <= level <= high:
                raise levels.error(target, f"preset {name!r}: level {level:g} of {target} is outside "
                                           f"[{low:g}, {high:g}]")
            checked[target] = float(level)
        out[name] = checked
    return out


def _devices(shown, base: Path, others: bool, show_name: str) -> tuple[DeviceSpec, ...]:
    devices = []
    for dev in shown.get("device", []):
        url, device = dev["url"]
        name = dev.get("mapping")
        mapping = device.mapping if name is None else None if name == "none" else show_mapping(name, base)
        if mapping is not None and not mapping.exists():
            raise dev.error("mapping", f"mapping file {str(mapping)!r} does not exist")
        devices.append((DeviceSpec(url, mapping, dev.get("label", device.label)), device, name == "none"))
    return unmapped_told(devices, others, f'add mapping = "FILE.toml" to its [[device]] in {show_name}')


def load_show(path: Path | str, space: ControlSpace | None = None) -> Show:
    """Read and validate a show file; UserError with ``file:line:col`` for the first problem."""
    from puppeteer.app.keys import check_binding
    from puppeteer.mapping.space import mapping_space
    path = Path(path)
    space = space or mapping_space()
    from puppeteer.bridge.urls import parse_output
    from puppeteer.render.antialias import antialias
    shown = read_show(path, {**show_checks(), "aa": lambda name: antialias(name).name, "output_url": parse_output})
    base = path.parent
    window, blink = section(shown, "window"), section(shown, "blink")
    out: dict[str, Any] = {key: window[key] for key in ("size", "fullscreen", "monitor", "msaa", "aa", "vsync",
                                                        "view") if key in window}
    if "aa" in window and "msaa" in window:
        raise window.error("aa", 'give aa or msaa, not both (msaa = N is aa = "msaaN")')
    if "scale" in window:
        out["scale"] = float(window["scale"])
    if window.get("dynamic_scale"):
        out["scale"] = AUTO
    for key, value in (("title", shown.get("title")), ("title", window.get("title")),
                       ("fps", window.get("fps")), ("preset_ease", shown.get("preset_ease")),
                       ("auto_blink", blink.get("auto")), ("blink_seed", blink.get("seed"))):
        if value is not None:
            out[key] = value
    for table, fields in (("overlay", {"visible": "overlay", "panel": "panel", "help": "help"}),
                          ("gaze", {"follow_cursor": "follow_cursor"})):
        checked = section(shown, table)
        out.update({attr: checked[key] for key, attr in fields.items() if key in checked})
    if "mappings" in shown:
        paths = [show_mapping(name, base) for name in shown["mappings"]]
        for p in paths:
            if not p.exists():
                raise shown.error("mappings", f"mapping file {str(p)!r} does not exist")
        out["mappings"] = tuple(paths)
    out["devices"] = _devices(shown, base, bool(out.get("mappings")), path.name)
    out["presets"] = _presets(section(shown, "presets"), space)
    keys = section(shown, "keys")
    for key, action in keys.items():
        try:
            check_binding(key, action, out["presets"])
        except UserError as exc:
            raise keys.error(key, str(exc)) from None
    out["keys"] = dict(keys.items())
    learn = section(shown, "learn")
    if "mapping" in learn:
        out["learn_mapping"] = base / Path(learn["mapping"]).expanduser()
    for table, attr in (("record", "record_folder"), ("screenshot", "screenshot_folder")):
        folder = section(shown, table).get("folder")
        if folder is not None:
            out[attr] = base / Path(folder).expanduser()
    if "take" in shown:
        out["take"] = _take(shown["take"], base)
    if "output" in shown:
        out["outputs"] = _outputs(shown["output"])
    return Show(path=path, **out)


def _outputs(tables) -> tuple:
    """The [[output]] specs (each URL already parsed by the schema's ``output_url`` check)."""
    specs: list = []
    for table in tables:
        spec = table["url"]
        if spec in specs:
            raise table.error("url", f"output {spec.url} is listed twice")
        specs.append(spec)
    return tuple(specs)


def unmapped_told(devices, others: bool, fix: str) -> tuple[DeviceSpec, ...]:
    """The specs, each device that nothing maps carrying its one line (``no_mapping_line``).

    ``devices`` are (spec, Resolved, refused) triples; a device is unmapped when it has no
    mapping of its own, the show plays no other mapping files (``others``) and the user did
    not say ``mapping = "none"`` on purpose."""
    out = []
    for spec, device, refused in devices:
        if spec.mapping is None and not others and not refused:
            spec = dataclasses.replace(spec, unmapped=no_mapping_line(device, fix))
        out.append(spec)
    return tuple(out)
