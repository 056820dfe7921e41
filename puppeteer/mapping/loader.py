"""Read a mapping file into validated BindingSpecs, or fail with one line: file, line, what, hints.

A performer edits mapping files between (or during) songs; a typo must never take the face
down. So every problem is reported as ``path:line: message`` with, for names, the closest valid
choices, and nothing is half-applied: the engine only swaps in a mapping that loaded completely
(see MappingEngine.try_load). tomllib reports the line of syntax errors; for everything else the
line is found by scanning the text for the entry's ``[[map]]`` header and the key inside it.
The file format is documented in docs/mappings.md.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from puppeteer.errors import UserError, unknown_name
from puppeteer.face.controls import ControlSpace
from puppeteer.inputs import profiles
from puppeteer.inputs.midi import address as midi_address
from puppeteer.mapping.space import mapping_space
from puppeteer.mapping.spec import ACTIONS, IDENTITY, OPTIONS, TOP_LEVEL, BindingSpec

_HEADER = re.compile(r"^\s*\[\[\s*map\s*\]\]")
_TABLE = re.compile(r"^\s*\[")
_AT_LINE = re.compile(r"\s*\(at line (\d+), column (\d+)\)")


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
                    raise UserError(f"{m.path}:{b.line}: target {t!r} combines by {b['combine']!r} here "
                                    f"but by {mode!r} in {path}:{line}")
    bindings = tuple(b for m in mappings for b in m.bindings)
    return Mapping(mappings[0].path, " + ".join(m.title for m in mappings), None, bindings,
                   tuple(p for m in mappings for p in m.files))


class _Lines:
    """Line numbers of entries and keys in the source text (1-based)."""

    def __init__(self, text: str) -> None:
        self.lines = text.splitlines()
        self.headers = [i + 1 for i, line in enumerate(self.lines) if _HEADER.match(line)]

    def entry(self, index: int) -> int:
        return self.headers[index] if index < len(self.headers) else 1

    def key(self, key: str, index: int | None = None, table: str | None = None) -> int:
        if index is not None and index < len(self.headers):
            start = self.headers[index]
            end = self.headers[index + 1] - 1 if index + 1 < len(self.headers) else len(self.lines)
        elif table is not None:
            pat = re.compile(rf"^\s*\[\s*{re.escape(table)}\s*\]")
            start = next((i + 1 for i, line in enumerate(self.lines) if pat.match(line)), 1)
            end = next((i for i in range(start, len(self.lines)) if _TABLE.match(self.lines[i])), len(self.lines))
        else:
            start, end = 1, (self.headers[0] - 1 if self.headers else len(self.lines))
        pat = re.compile(rf"^\s*[\"']?{re.escape(key)}[\"']?\s*=")
        for n in range(start, end + 1):
            if n - 1 < len(self.lines) and pat.match(self.lines[n - 1]):
                return n
        return start


def load_mapping(path: Path | str, space: ControlSpace | None = None) -> Mapping:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise UserError(f"{path}: cannot read mapping file ({exc.strerror or exc})") from None
    return parse_mapping(text, path, space)


def parse_mapping(text: str, path: Path | str = "<mapping>", space: ControlSpace | None = None) -> Mapping:
    path = Path(path)
    space = space or mapping_space()
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = str(exc)
        found = _AT_LINE.search(msg)
        line = found.group(1) if found else "?"
        raise UserError(f"{path}:{line}: TOML syntax error: {_AT_LINE.sub('', msg)}") from None
    lines = _Lines(text)

    def fail(line: int, message: str) -> UserError:
        return UserError(f"{path}:{line}: {message}")

    for key in data:
        if key not in TOP_LEVEL:
            raise fail(lines.key(key), str(unknown_name("top-level key", key, TOP_LEVEL)))
    device = data.get("device")
    if device is not None and not isinstance(device, str):
        raise fail(lines.key("device"), f"device: expected a string, got {device!r}")
    defaults = data.get("defaults", {})
    if not isinstance(defaults, dict):
        raise fail(lines.key("defaults"), "defaults must be a table: [defaults]")
    inheritable = [k for k in OPTIONS if k not in IDENTITY]
    checked_defaults: dict[str, Any] = {}
    for key, value in defaults.items():
        line = lines.key(key, table="defaults")
        if key not in inheritable:
            raise fail(line, str(unknown_name("option in [defaults]", key, inheritable)))
        checked_defaults[key] = _check(key, value, lambda m: fail(line, m))
    entries = data.get("map", [])
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise fail(lines.key("map"), "map entries are written as [[map]] tables")
    bindings = [_entry(i, e, device, checked_defaults, space, lines, fail) for i, e in enumerate(entries)]
    _check_combine(bindings, lines, fail)
    title = data.get("title", path.stem)
    return Mapping(path, str(title), device, tuple(bindings))


def _check(key: str, value: Any, fail) -> Any:
    try:
        return OPTIONS[key].check(value)
    except ValueError as exc:
        raise fail(f"{key}: {exc}") from None


def _entry(index: int, entry: dict, file_device, defaults, space, lines: _Lines, fail) -> BindingSpec:
    head = lines.entry(index)
    opts: dict[str, Any] = {k: o.default for k, o in OPTIONS.items()}
    opts.update(defaults)
    for key, value in entry.items():
        line = lines.key(key, index)
        if key not in OPTIONS:
            raise fail(line, str(unknown_name("mapping option", key, OPTIONS)))
        opts[key] = _check(key, value, lambda m, line=line: fail(line, m))
    if "control" not in entry:
        raise fail(head, "this [[map]] entry has no control (e.g. control = \"fader1\")")
    given = [k for k in ("target", "targets", "action") if k in entry]
    if len(given) != 1:
        raise fail(head, "each [[map]] entry needs exactly one of target, targets or action"
                   + (f" (it has {', '.join(given)})" if given else ""))
    targets: tuple[str, ...] = ()
    action = arg = None
    if "action" in entry:
        action, _, arg = entry["action"].partition(":")
        if action not in ACTIONS:
            raise fail(lines.key("action", index), str(unknown_name("action", action, ACTIONS)))
        if action == "preset" and not arg:
            raise fail(lines.key("action", index), "action preset needs a name: action = \"preset:<name>\"")
        arg = arg or None
    else:
        key = "target" if "target" in entry else "targets"
        targets = (opts[key],) if key == "target" else opts[key]
        for t in targets:
            try:
                space.check_target(t)
            except UserError as exc:
                raise fail(lines.key(key, index), str(exc)) from None
    device = entry.get("device", file_device)
    opts["device"] = device
    address, kind_hint = _resolve(entry["control"], device, entry, lambda k, m: fail(lines.key(k, index), m))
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


def _check_combine(bindings: list[BindingSpec], lines: _Lines, fail) -> None:
    seen: dict[str, tuple[str, int]] = {}
    for b in bindings:
        for t in b.targets:
            mode = b["combine"]
            if t in seen and seen[t][0] != mode:
                raise fail(lines.key("combine", b.index) if "combine" in b.options else b.line,
                           f"target {t!r} combines by {mode!r} here but by {seen[t][0]!r} on line {seen[t][1]}")
            seen.setdefault(t, (mode, b.line))
