"""The show file: which devices a performance uses, their mappings, presets, keys and the window.

A show is a TOML file (format in ``docs/live.md``); ``load_show`` validates all of it before
anything is used and fails with one line, ``file:line:col: key: what is wrong`` (read and
placed by ``puppeteer.configfile``), with the valid choices for names. The live app hot-reloads
it: a show that fails to load leaves the running one in place (see ``live.py``). Relative paths are relative to the show file; a mapping name that is
not a file there is looked up in ``configs/mappings/`` (so ``mapping = "nanokontrol2.toml"``
means the shipped default).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from puppeteer import configfile, resources
from puppeteer.errors import UserError, unknown_name
from puppeteer.face.controls import ControlSpace
from puppeteer.render.offscreen import parse_size

TOP = ("title", "doc", "mappings", "window", "device", "presets", "keys", "overlay", "gaze",
       "blink", "learn", "record", "screenshot", "preset_ease", "take")
WINDOW = ("size", "fullscreen", "monitor", "aa", "msaa", "scale", "vsync", "fps", "title", "view")
DEVICE = ("url", "mapping", "label")
OVERLAY = ("visible", "panel", "help")
GAZE = ("follow_cursor",)
BLINK = ("auto", "seed")
LEARN = ("mapping",)
FOLDER = ("folder",)
TAKE = ("path", "mode", "loop", "speed", "start", "play", "release")
EMPTY_HINT = "it needs at least one [[device]], mappings = [...] or a [take]"


@dataclass(frozen=True)
class DeviceSpec:
    url: str
    mapping: Path | None          # None: no mapping of its own
    label: str


@dataclass(frozen=True)
class TakeSpec:
    """The show's ``[take]``: a take (or OpenFace .csv) playing underneath live input.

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


class _Where:
    """Errors at a key of the show, placed by the file's Document (``device`` is an array of tables)."""

    def __init__(self, doc: configfile.Document) -> None:
        self.doc = doc

    def error(self, message: str, key: str | None = None, table: str | None = None, index: int = 0) -> UserError:
        keypath: tuple = ()
        if table is not None:
            keypath = tuple(table.split(".", 1)) + ((index,) if table == "device" else ())
        if key is not None:
            keypath += (key,)
        return self.doc.error(keypath, message)


def _keys(table: dict, allowed: tuple[str, ...], where: _Where, name: str | None, index: int = 0) -> None:
    for key in table:
        if key not in allowed:
            what = "top-level key" if name is None else "key"
            message = str(unknown_name(what, key, allowed))
            if name is not None:
                message = message.replace(f"{key!r}", f"{key!r} in [{name}]", 1)
            raise where.error(message, key, name, index)


def _typed(value: Any, kind, what: str, where: _Where, key: str, table: str | None, index: int = 0):
    ok = isinstance(value, kind) and not (kind is not bool and isinstance(value, bool))
    if not ok:
        names = {str: "a string", bool: "true or false", int: "an integer", (int, float): "a number",
                 list: "a list", dict: "a table"}
        raise where.error(f"{what} must be {names.get(kind, kind)}, got {configfile.describe(value)}",
                          key, table, index)
    return value


def resolve_mapping(name: str, base: Path) -> Path:
    """A mapping path from a show: relative to the show's folder, else a shipped default."""
    path = Path(name).expanduser()
    if not path.is_absolute():
        local = base / path
        if local.exists() or path.parent != Path("."):
            return local
        shipped = resources.config_path("mappings", name)
        return shipped if shipped.exists() else local
    return path


def default_mapping_for(url: str) -> Path | None:
    """The shipped default mapping of the device a URL names (``sim:nanokontrol2``,
    ``midi:nanokontrol2``, ``sim:gamepad``), or None if no profile is known for it."""
    from puppeteer.inputs import profiles
    scheme, _, rest = url.partition(":")
    name = rest.split("?", 1)[0]
    sim_profiles = {"gamepad": "dualshock4", "sliders": "sliderbox8"}
    name = sim_profiles.get(name, name) if scheme == "sim" else name
    try:
        profile = profiles.get(name)
    except UserError:
        profile = profiles.match_port(name) if name else None
        if profile is None:
            for kind in ("hid", "serial"):
                try:
                    profile = profiles.match_port(name, kind) if name else None
                except Exception:  # a kind without port matching
                    profile = None
                if profile is not None:
                    break
    if profile is None:
        return None
    path = profile.mapping_path()
    return path if path is not None and path.exists() else None


def _take(table: Any, where: _Where, base: Path) -> TakeSpec:
    from puppeteer.takes.player import MODES
    from puppeteer.takes.transport import Transport
    _typed(table, dict, "[take]", where, "take", None)
    _keys(table, TAKE, where, "take")
    if "path" not in table:
        raise where.error("[take] needs path = \"...\" (a take file or an OpenFace .csv)", None, "take")
    path = base / Path(_typed(table["path"], str, "path", where, "path", "take")).expanduser()
    if not path.is_file():
        raise where.error(f"take file {str(path)!r} does not exist", "path", "take")
    out: dict[str, Any] = {"path": path}
    if "mode" in table:
        mode = _typed(table["mode"], str, "mode", where, "mode", "take")
        if mode not in MODES:
            raise where.error(str(unknown_name("take mode", mode, MODES)), "mode", "take")
        out["mode"] = mode
    for key in ("loop", "play"):
        if key in table:
            out[key] = _typed(table[key], bool, key, where, key, "take")
    for key, low, high in (("speed", Transport.MIN_SPEED, Transport.MAX_SPEED), ("start", 0.0, 1e7),
                           ("release", 0.0, 60.0)):
        if key in table:
            value = float(_typed(table[key], (int, float), key, where, key, "take"))
            if not low <= value <= high:
                raise where.error(f"{key} {value:g} is out of range {low:g}..{high:g}", key, "take")
            out[key] = value
    return TakeSpec(**out)


def load_show(path: Path | str, space: ControlSpace | None = None) -> Show:
    """Read and validate a show file; UserError with ``file:line`` for the first problem."""
    from puppeteer.inputs.open import SCHEMES, parse_url
    from puppeteer.mapping.space import mapping_space
    path = Path(path)
    space = space or mapping_space()
    doc = configfile.read(path, "show file", EMPTY_HINT)
    data, where = doc.data, _Where(doc)
    base = path.parent
    _keys(data, TOP, where, None)
    out: dict[str, Any] = {}
    if "title" in data:
        out["title"] = _typed(data["title"], str, "title", where, "title", None)

    window = _typed(data.get("window", {}), dict, "[window]", where, "window", None)
    _keys(window, WINDOW, where, "window")
    if "size" in window:
        size = _typed(window["size"], str, "size", where, "size", "window")
        try:
            out["size"] = parse_size(size)
        except UserError as exc:
            raise where.error(str(exc), "size", "window") from None
    for key, kind in (("fullscreen", bool), ("vsync", bool)):
        if key in window:
            out[key] = _typed(window[key], kind, key, where, key, "window")
    if "monitor" in window:
        out["monitor"] = _typed(window["monitor"], int, "monitor", where, "monitor", "window")
        if out["monitor"] < 0:
            raise where.error(f"monitor must be 0 or more, got {out['monitor']}", "monitor", "window")
    if "msaa" in window:
        msaa = _typed(window["msaa"], int, "msaa", where, "msaa", "window")
        if msaa not in (0, 1, 2, 4, 8, 16):
            raise where.error(f"msaa {msaa} is not a sample count; valid: 0, 2, 4, 8, 16", "msaa", "window")
        out["msaa"] = msaa
    if "aa" in window:
        from puppeteer.render.antialias import antialias
        if "msaa" in window:
            raise where.error("give aa or msaa, not both (msaa = N is aa = \"msaaN\")", "aa", "window")
        aa = _typed(window["aa"], str, "aa", where, "aa", "window")
        try:
            out["aa"] = antialias(aa).name
        except UserError as exc:
            raise where.error(str(exc), "aa", "window") from None
    if "scale" in window:
        from puppeteer.render.scale import parse_scale
        scale = _typed(window["scale"], (int, float, str), "scale", where, "scale", "window")
        try:
            out["scale"] = parse_scale(scale)
        except UserError as exc:
            raise where.error(str(exc), "scale", "window") from None
    if "fps" in window:
        fps = _typed(window["fps"], (int, float), "fps", where, "fps", "window")
        if not 1 <= fps <= 1000:
            raise where.error(f"fps {fps} is out of range 1..1000", "fps", "window")
        out["fps"] = float(fps)
    if "title" in window:
        out["title"] = _typed(window["title"], str, "title", where, "title", "window")
    if "view" in window:
        from puppeteer.render.camera import VIEWS
        view = _typed(window["view"], str, "view", where, "view", "window")
        if view not in VIEWS:
            raise where.error(str(unknown_name("view", view, VIEWS)), "view", "window")
        out["view"] = view

    devices = []
    raw_devices = data.get("device", [])
    if not isinstance(raw_devices, list):
        raise where.error("device must be written [[device]] (a list of tables)", None, "device")
    for i, dev in enumerate(raw_devices):
        _typed(dev, dict, "[[device]]", where, "device", None)
        _keys(dev, DEVICE, where, "device", i)
        if "url" not in dev:
            raise where.error("[[device]] needs url = \"...\" (e.g. \"sim:nanokontrol2\", \"midi:nanokontrol2\")",
                              None, "device", i)
        url = _typed(dev["url"], str, "url", where, "url", "device", i)
        try:
            scheme, _, _ = parse_url(url)
            if scheme not in SCHEMES:
                raise UserError(f"unknown input scheme {scheme!r} in {url!r}; valid: {', '.join(SCHEMES)}")
        except UserError as exc:
            raise where.error(str(exc), "url", "device", i) from None
        if "mapping" in dev:
            name = _typed(dev["mapping"], str, "mapping", where, "mapping", "device", i)
            mapping = None if name == "none" else resolve_mapping(name, base)
        else:
            mapping = default_mapping_for(url)
        if mapping is not None and not mapping.exists():
            raise where.error(f"mapping file {str(mapping)!r} does not exist", "mapping", "device", i)
        label = _typed(dev.get("label", url.split("?", 1)[0]), str, "label", where, "label", "device", i)
        devices.append(DeviceSpec(url, mapping, label))
    out["devices"] = tuple(devices)

    if "mappings" in data:
        names = _typed(data["mappings"], list, "mappings", where, "mappings", None)
        paths = []
        for name in names:
            _typed(name, str, "each of mappings", where, "mappings", None)
            p = resolve_mapping(name, base)
            if not p.exists():
                raise where.error(f"mapping file {str(p)!r} does not exist", "mappings", None)
            paths.append(p)
        out["mappings"] = tuple(paths)

    presets = _typed(data.get("presets", {}), dict, "[presets]", where, "presets", None)
    out["presets"] = {}
    for name, levels in presets.items():
        table = f"presets.{name}"
        _typed(levels, dict, f"preset {name!r}", where, name, "presets")
        checked = {}
        for target, level in levels.items():
            try:
                space.check_target(target)
            except UserError as exc:
                raise where.error(f"preset {name!r}: {exc}", target, table) from None
            _typed(level, (int, float), f"preset {name!r} level of {target}", where, target, table)
            low, high = (space.control(target).low, space.control(target).high) if ":" not in target else (0.0, 1.0)
            if not low <= level <= high:
                raise where.error(f"preset {name!r}: level {level} of {target} is outside [{low:g}, {high:g}]",
                                  target, table)
            checked[target] = float(level)
        out["presets"][name] = checked

    keys = _typed(data.get("keys", {}), dict, "[keys]", where, "keys", None)
    out["keys"] = {}
    from puppeteer.app.keys import check_binding
    for key, action in keys.items():
        _typed(action, str, f"action of key {key!r}", where, key, "keys")
        try:
            check_binding(key, action, out["presets"])
        except UserError as exc:
            raise where.error(str(exc), key, "keys") from None
        out["keys"][key] = action

    for table, allowed, fields in (("overlay", OVERLAY, {"visible": "overlay", "panel": "panel", "help": "help"}),
                                   ("gaze", GAZE, {"follow_cursor": "follow_cursor"}),
                                   ("blink", BLINK, {"auto": "auto_blink"})):
        section = _typed(data.get(table, {}), dict, f"[{table}]", where, table, None)
        _keys(section, allowed, where, table)
        for key, attr in fields.items():
            if key in section:
                out[attr] = _typed(section[key], bool, key, where, key, table)
    if "seed" in data.get("blink", {}):
        out["blink_seed"] = _typed(data["blink"]["seed"], int, "seed", where, "seed", "blink")
    if "preset_ease" in data:
        ease = _typed(data["preset_ease"], (int, float), "preset_ease", where, "preset_ease", None)
        if not 0 <= ease <= 10:
            raise where.error(f"preset_ease {ease} s is out of range 0..10", "preset_ease", None)
        out["preset_ease"] = float(ease)

    learn = _typed(data.get("learn", {}), dict, "[learn]", where, "learn", None)
    _keys(learn, LEARN, where, "learn")
    if "mapping" in learn:
        out["learn_mapping"] = base / Path(_typed(learn["mapping"], str, "mapping", where, "mapping", "learn")).expanduser()
    for table, attr in (("record", "record_folder"), ("screenshot", "screenshot_folder")):
        section = _typed(data.get(table, {}), dict, f"[{table}]", where, table, None)
        _keys(section, FOLDER, where, table)
        if "folder" in section:
            out[attr] = base / Path(_typed(section["folder"], str, "folder", where, "folder", table)).expanduser()
    if "take" in data:
        out["take"] = _take(data["take"], where, base)
    if not out["devices"] and "mappings" not in out and not out["presets"] and "take" not in out:
        raise where.error("the show has no [[device]], no mappings, no presets and no [take]: nothing to perform with")
    return Show(path=path, **out)
