"""Read a mapping file into validated BindingSpecs, or fail with one line: file, line, what, hints.

A performer edits mapping files between (or during) songs; a typo must never take the face
down. So every problem is reported as ``path:line: message`` with, for names, the closest valid
choices, and nothing is half-applied: the engine only swaps in a mapping that loaded completely
(see MappingEngine.try_load). The file is read and parsed by ``puppeteer.configfile``, which
reports syntax errors where tomllib stopped and everything else at the key's own line and
column (``FILE:LINE:COL: map[3].target: ...``, entries counted from 1).
The file format is documented in docs/mappings.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from puppeteer import configfile
from puppeteer.errors import UserError, unknown_name
from puppeteer.face.controls import ControlSpace
from puppeteer.inputs import profiles
from puppeteer.inputs.midi import address as midi_address
from puppeteer.mapping.space import mapping_space
from puppeteer.mapping.spec import ACTIONS, IDENTITY, OPTIONS, TOP_LEVEL, BindingSpec

EMPTY_HINT = 'it needs [[map]] entries (e.g. control = "fader1", target = "jaw_open")'


@dataclass(frozen=True)
class Mapping:
    path: Path
    title: str
    device: str | None
    bindings: tuple[BindingSpec, ...]
    paths: tuple[Path, ...] = ()   # every file a merged mapping came from (see merge)

    @property
    def files(self) -> tuple[Path, ...]:
        return self.paths or (self.path,)


def merge(mappings: list[Mapping]) -> Mapping:
    """Several mapping files played together (one per controller, say); the first names it.

    Entries keep their own devices; a target that two files combine differently is refused.
    """
    if len(mappings) == 1:
        return mappings[0]
    seen: dict[str, tuple[str, Path, int]] = {}
    for m in mappings:
        for b in m.bindings:
            for t in b.targets:
                mode, path, line = seen.setdefault(t, (b["combine"], m.path, b.line))
                if mode != b["combine"]:
                    raise configfile.ConfigError(m.path, f"target {t!r} combines by {b['combine']!r} here "
                                                         f"but by {mode!r} in {path}:{line}", b.line)
    bindings = tuple(b for m in mappings for b in m.bindings)
    return Mapping(mappings[0].path, " + ".join(m.title for m in mappings), None, bindings,
                   tuple(p for m in mappings for p in m.files))


def holds_anything(path: Path | str) -> bool:
    """Whether a mapping file exists with anything in it to load. A learn file with nothing but
    comments (every learned binding removed) is nothing learned yet, not a broken mapping; a file
    that does not parse counts, so that ``load_mapping`` reports it."""
    path = Path(path)
    if not path.exists():
        return False
    try:
        return bool(configfile.read(path, "mapping file", allow_empty=True).data)
    except UserError:
        return True


def load_mapping(path: Path | str, space: ControlSpace | None = None) -> Mapping:
    return _parse(configfile.read(path, "mapping file", EMPTY_HINT), space)


def parse_mapping(text: str, path: Path | str = "<mapping>", space: ControlSpace | None = None) -> Mapping:
    return _parse(configfile.parse(text, path, "mapping file", EMPTY_HINT), space)


def _parse(doc: configfile.Document, space: ControlSpace | None) -> Mapping:
    path, data = doc.path, doc.data
    space = space or mapping_space()
    fail = doc.error

    for key in data:
        if key not in TOP_LEVEL:
            raise fail((key,), str(unknown_name("top-level key", key, TOP_LEVEL)))
    device = data.get("device")
    if device is not None and not isinstance(device, str):
        raise fail(("device",), f"expected a string, got {configfile.describe(device)}")
    title = data.get("title", path.stem)
    if not isinstance(title, str):
        raise fail(("title",), f"expected a string, got {configfile.describe(title)}")
    defaults = data.get("defaults", {})
    if not isinstance(defaults, dict):
        raise fail(("defaults",), "defaults must be a table: [defaults]")
    inheritable = [k for k in OPTIONS if k not in IDENTITY]
    checked_defaults: dict[str, Any] = {}
    for key, value in defaults.items():
        where = ("defaults", key)
        if key not in inheritable:
            raise fail(where, str(unknown_name("option in [defaults]", key, inheritable)))
        checked_defaults[key] = _check(key, value, lambda m, where=where: fail(where, m))
    entries = data.get("map", [])
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise fail(("map",), "map entries are written as [[map]] tables")
    bindings = [_entry(i, e, device, checked_defaults, space, doc) for i, e in enumerate(entries)]
    _check_combine(bindings, doc)
    return Mapping(path, title, device, tuple(bindings))


def _check(key: str, value: Any, fail) -> Any:
    try:
        return OPTIONS[key].check(value)
    except ValueError as exc:
        raise fail(str(exc)) from None


def _entry(index: int, entry: dict, file_device, defaults, space, doc: configfile.Document) -> BindingSpec:
    head = doc.line_of(("map", index))

    def fail(key: str | None, message: str) -> UserError:
        return doc.error(("map", index) + ((key,) if key else ()), message)

    opts: dict[str, Any] = {k: o.default for k, o in OPTIONS.items()}
    opts.update(defaults)
    for key, value in entry.items():
        if key not in OPTIONS:
            raise fail(key, str(unknown_name("mapping option", key, OPTIONS)))
        opts[key] = _check(key, value, lambda m, key=key: fail(key, m))
    if "control" not in entry:
        raise fail(None, "this [[map]] entry has no control (e.g. control = \"fader1\")")
    given = [k for k in ("target", "targets", "action") if k in entry]
    if len(given) != 1:
        raise fail(None, "each [[map]] entry needs exactly one of target, targets or action"
                   + (f" (it has {', '.join(given)})" if given else ""))
    targets: tuple[str, ...] = ()
    action = arg = None
    if "action" in entry:
        action, _, arg = entry["action"].partition(":")
        if action not in ACTIONS:
            raise fail("action", str(unknown_name("action", action, ACTIONS)))
        if action == "preset" and not arg:
            raise fail("action", "action preset needs a name: action = \"preset:<name>\"")
        arg = arg or None
    else:
        key = "target" if "target" in entry else "targets"
        targets = (opts[key],) if key == "target" else opts[key]
        for t in targets:
            try:
                space.check_target(t)
            except UserError as exc:
                raise fail(key, str(exc)) from None
    device = entry.get("device", file_device)
    opts["device"] = device
    address, kind_hint = _resolve(entry["control"], device, entry, fail)
    mode = entry.get("mode") or defaults.get("mode") or _default_mode(address, kind_hint, action)
    if "encoding" not in entry and kind_hint and kind_hint.encoding:
        opts["encoding"] = kind_hint.encoding
    opts["mode"] = mode
    return BindingSpec(index, head, device, entry["control"], address, targets, action, arg, mode, opts)


def _resolve(control: str, device: str | None, entry: dict, fail):
    """The device address of ``control`` and its profile entry, if any."""
    profile = None
    if device:
        found = [p for p in profiles.profiles().values() if p.name.lower() == device.lower()]
        profile = found[0] if found else None
    spec = None
    if profile is not None:
        try:
            address = profile.address_of(control)
        except UserError as exc:
            raise fail("control", str(exc)) from None
        spec = profile.controls.get(control)
    else:
        address = control
    if "channel" in entry:
        try:
            parsed = midi_address.parse(address)
        except ValueError:
            raise fail("channel", f"channel only applies to MIDI controls, not {control!r}") from None
        address = str(parsed.on_channel(OPTIONS["channel"].check(entry["channel"])))
    return address, spec


def _default_mode(address: str, spec, action: str | None) -> str:
    if action:
        return "momentary"
    if spec is not None:
        if spec.type in ("button", "pad"):
            return "momentary"
        if spec.type == "encoder" and spec.encoding:
            return "relative"
    return "momentary" if address.startswith("note:") else "absolute"


def _check_combine(bindings: list[BindingSpec], doc: configfile.Document) -> None:
    seen: dict[str, tuple[str, int]] = {}
    for b in bindings:
        for t in b.targets:
            mode = b["combine"]
            if t in seen and seen[t][0] != mode:
                raise doc.error(("map", b.index, "combine"),
                                f"target {t!r} combines by {mode!r} here but by {seen[t][0]!r} on line {seen[t][1]}")
            seen.setdefault(t, (mode, b.line))
