"""MIDI learn as an API: arm a target, move a control, the binding is written to the mapping file.

``arm(target)`` (or ``arm(action="record")``) waits for the next control that clearly moves: a
note or pad strike, an encoder step, or an absolute control that travels more than ``threshold``
from where it was first seen after arming (so a noisy pot resting nearby does not get bound by
accident). The control is named the way a person would write it: the profile's name for the
device and control (``nanokontrol2`` / ``fader3``) when a profile knows them, else the port name
and address. The mapping file is then edited with tomlkit, which keeps every comment, blank line
and key order of the user's file: an entry with exactly this target gets its control replaced,
otherwise a new ``[[map]]`` entry is appended. The file is written atomically and the engine
reloads it; the event that was learned already drives the new binding.
"""

from __future__ import annotations

import os
import tempfile
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import tomlkit
import tomlkit.exceptions

from puppeteer import configfile
from puppeteer.errors import UserError, unknown_name
from puppeteer.inputs import profiles
from puppeteer.inputs.events import ControlEvent
from puppeteer.mapping.spec import ACTIONS


@dataclass(frozen=True)
class Learned:
    device: str
    control: str
    target: str | None
    action: str | None
    path: Path


class Learner:
    threshold = 0.1

    def __init__(self, engine, path: Path | str | None = None) -> None:
        self.engine = engine
        self.path = Path(path) if path else None
        self.armed_for: tuple[str | None, str | None] | None = None
        self.last: Learned | None = None
        self.error: str | None = None   # why the last learn could not be saved, for the overlay
        self._callbacks: list[Callable[[Learned], None]] = []
        self._baseline: dict[tuple[str, str], float] = {}
        self._lock = threading.Lock()
        engine.observe(self.observe)

    @property
    def armed(self) -> bool:
        return self.armed_for is not None

    def on_learned(self, callback: Callable[[Learned], None]) -> None:
        self._callbacks.append(callback)

    def arm(self, target: str | None = None, action: str | None = None) -> None:
        """Wait for a control to bind to ``target`` (a face target) or ``action``."""
        if (target is None) == (action is None):
            raise UserError("learn needs exactly one of a target or an action")
        if target is not None:
            self.engine.state.space.check_target(target)
        elif action is not None and action.partition(":")[0] not in ACTIONS:
            raise unknown_name("action", action.partition(":")[0], ACTIONS)
        if self._file() is None:
            raise UserError("learn needs a mapping file to write to (none is loaded, or several are: "
                            "give Learner(engine, path))")
        with self._lock:
            self.armed_for = (target, action)
            self._baseline.clear()

    def cancel(self) -> None:
        with self._lock:
            self.armed_for = None

    # -- events ----------------------------------------------------------------------------
    def observe(self, ev: ControlEvent) -> None:
        if self.armed_for is None or not self._moved(ev):
            return
        with self._lock:
            target, action = self.armed_for
            self.armed_for = None
        try:
            self.last = self.bind(ev, target, action)
        except (UserError, OSError) as exc:  # a broken or unwritable file: say so, keep playing
            self.error = str(exc)
            return
        self.error = None
        for callback in self._callbacks:
            callback(self.last)

    def _moved(self, ev: ControlEvent) -> bool:
        if ev.kind == "note":
            return ev.velocity > 0.0
        if ev.relative:
            return ev.value != 0.0
        key = (ev.device, ev.control)
        start = self._baseline.setdefault(key, ev.value)
        return abs(ev.value - start) >= self.threshold

    # -- the file --------------------------------------------------------------------------
    def _file(self) -> Path | None:
        if self.path is not None:
            return self.path
        mapping = self.engine.mapping
        if mapping is None or len(mapping.files) != 1:
            return None  # nothing loaded, or several files: the caller must say which to edit
        return mapping.path

    def bind(self, ev: ControlEvent, target: str | None, action: str | None) -> Learned:
        """Write the binding for ``ev``'s control and reload the engine."""
        path = self._file()
        if path is None:
            raise UserError("learn needs a mapping file to write to (none is loaded, or several are)")
        address = self._finest(ev)
        profile = profiles.match_port(ev.device)
        name = profile.name_of(address) if profile else None
        device = profile.name if profile and name else ev.device
        control = name or address
        text = configfile.read(path, "mapping file", allow_empty=True).text if path.exists() else (
            "# Mapping written by MIDI learn. Format: docs/mappings.md.\n")
        try:
            doc = tomlkit.parse(text)        # checked above; tomlkit keeps the comments when written back
        except tomlkit.exceptions.ParseError as exc:
            raise configfile.ConfigError(path, f"TOML syntax error: {str(exc).split(' at line')[0]}",
                                         exc.line, exc.col) from None
        write_binding(doc, device, control, target, action)
        _atomic_write(path, tomlkit.dumps(doc))
        files = self.engine.mapping.files if self.engine.mapping else ()
        self.engine.load(*(files if path in files else (*files, path)))
        return Learned(device, control, target, action, path)


    def _finest(self, ev: ControlEvent) -> str:
        """A 7-bit CC whose device also sends it as a 14-bit pair is learned as the pair."""
        kind, _, rest = ev.control.partition(":")
        channel, _, number = rest.partition(":")
        if kind == "cc" and number.isdigit() and int(number) < 32:
            fine = f"cc14:{channel}:{number}"
            if (ev.device, fine) in self.engine.activity:
                return fine
        return ev.control


def write_binding(doc, device: str, control: str, target: str | None, action: str | None) -> None:
    """Edit the parsed document in place: rebind the entry of ``target`` or append one."""
    if "map" not in doc:
        doc.append("map", tomlkit.aot())
    entries = doc["map"]
    same_device = doc.get("device") == device
    key, value = ("target", target) if target is not None else ("action", action)
    for entry in entries:
        if entry.get(key) == value:
            entry["control"] = control
            if same_device:
                if "device" in entry:
                    del entry["device"]
            else:
                entry["device"] = device
            return
    table = tomlkit.table()
    table.add(tomlkit.comment("bound by MIDI learn"))
    if not same_device:
        table.add("device", device)
    table.add("control", control)
    table.add(key, value)
    entries.append(table)


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
