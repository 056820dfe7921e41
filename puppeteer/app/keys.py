"""Keyboard bindings: key name -> app action, the same action names a mapping file uses.

A key press and a controller button that fires ``action = "neutral"`` end in the same handler
(``actions.py``), so the keyboard is one more controller. The defaults below are what the help
overlay lists; a show's ``[keys]`` table adds to them or replaces single keys
(``"1" = "preset:smile"``, ``"x" = "none"`` to unbind). Key names are those of
``puppeteer.render.window.KEY_NAMES``: letters, digits, ``f1``..``f12``, ``escape``, ``space``,
``tab``, ``left``, ``right`` ...; a modifier is written in front (``"ctrl+s"``).
"""

from __future__ import annotations

from puppeteer.errors import UserError, unknown_name

#: app actions a key can fire (the mapping layer's ACTIONS plus the app's own)
APP_ACTIONS = ("record", "neutral", "preset", "blink", "learn", "screenshot", "overlay", "panel",
               "help", "fullscreen", "quit", "gaze", "camera", "play", "seek", "goto", "loop", "speed", "none")
KEY_NAMES = tuple("abcdefghijklmnopqrstuvwxyz0123456789") + tuple(f"f{i}" for i in range(1, 13)) + (
    "escape", "space", "tab", "enter", "backspace", "delete", "insert", "left", "right", "up", "down",
    "page_up", "page_down", "home", "end", "minus", "equal", "comma", "period", "slash")
MODIFIERS = ("ctrl", "shift", "alt", "super")

DEFAULT_KEYS: dict[str, str] = {
    "0": "neutral", "n": "neutral",
    "b": "blink", "shift+b": "blink:toggle",
    "r": "record",
    "s": "screenshot", "f12": "screenshot",
    "o": "overlay", "tab": "overlay",
    "p": "panel",
    "h": "help", "f1": "help",
    "f": "fullscreen", "f11": "fullscreen",
    "g": "gaze",
    "c": "camera",
    "escape": "quit", "q": "quit",
    # the transport of a playing take (puppeteer play, a show's [take]); see takes/transport.py
    "space": "play", "left": "seek:-5", "right": "seek:+5", "shift+left": "seek:-1", "shift+right": "seek:+1",
    "home": "goto:start", "end": "goto:end", "l": "loop", "minus": "speed:slower", "equal": "speed:faster",
    "backspace": "speed:1", "comma": "speed:reverse",
}

#: what each action does, for the help overlay
DESCRIPTIONS = {
    "neutral": "neutral face", "blink": "blink", "blink:toggle": "automatic blinking on/off", "record": "record start/stop",
    "screenshot": "screenshot (PNG)", "overlay": "overlay on/off", "panel": "control panel on/off",
    "help": "this help", "fullscreen": "fullscreen on/off", "gaze": "gaze follows the cursor on/off",
    "camera": "reset the camera", "quit": "quit (press twice)", "play": "play/pause the take",
    "seek": "seek the take by", "goto:start": "to the take's start", "goto:end": "to the take's end",
    "goto": "to take time", "loop": "loop the take on/off", "speed:slower": "half the take's speed",
    "speed:faster": "double the take's speed", "speed:1": "the take at normal speed",
    "speed:reverse": "play the take backwards/forwards", "speed": "take speed", "learn": "learn the selected slider", "preset": "preset",
}


def split_key(key: str) -> tuple[frozenset, str]:
    """'ctrl+s' -> ({'ctrl'}, 's'); UserError naming valid keys and modifiers."""
    parts = key.lower().split("+")
    name, mods = parts[-1], parts[:-1]
    for mod in mods:
        if mod not in MODIFIERS:
            raise unknown_name("key modifier", mod, MODIFIERS)
    if name not in KEY_NAMES:
        raise unknown_name("key", name, KEY_NAMES)
    return frozenset(mods), name


def check_binding(key: str, action: str, presets: dict | None = None) -> None:
    """Validate one ``key = action`` pair (show files); UserError otherwise."""
    split_key(key)
    name, _, arg = action.partition(":")
    if name not in APP_ACTIONS:
        raise unknown_name("action", name, APP_ACTIONS)
    if name == "preset":
        if not arg:
            raise UserError("preset needs a name: preset:<name>")
        if presets is not None and arg not in presets and not arg.startswith("expression:"):
            raise unknown_name("preset", arg, presets or ["(none defined)"])
    if name == "blink" and arg not in ("", "trigger", "on", "off", "toggle"):
        raise UserError(f"unknown blink action {arg!r}; valid: trigger, on, off, toggle")
    if name == "seek":
        try:
            float(arg)
        except ValueError:
            raise UserError(f"seek needs seconds, e.g. seek:+5 or seek:-5, got {action!r}") from None
    if name in ("play", "goto", "loop", "speed"):
        from puppeteer.takes.transport import Transport, command  # noqa: PLC0415 - the transport only when a key binding is checked
        command(Transport(1.0), name, arg, 0.0)     # the transport's own check of the argument


class KeyMap:
    """Key presses -> action strings, defaults overlaid with a show's ``[keys]``."""

    def __init__(self, overrides: dict[str, str] | None = None, presets: list[str] | None = None) -> None:
        self.bindings: dict[tuple[frozenset, str], str] = {}
        for key, action in DEFAULT_KEYS.items():
            self.bindings[split_key(key)] = action
        for i, name in enumerate((presets or [])[:9], start=1):     # 1..9: the presets in order
            self.bindings[(frozenset(), str(i))] = f"preset:{name}"
        for key, action in (overrides or {}).items():
            self.bindings[split_key(key)] = action

    def action_for(self, name: str, mods: frozenset = frozenset()) -> str | None:
        held = frozenset(m for m in mods if m in MODIFIERS)
        action = self.bindings.get((held, name))
        if action is None and "shift" in held:         # shift alone does not change the key
            action = self.bindings.get((held - {"shift"}, name))
        return None if action in (None, "none") else action

    def help_rows(self) -> list[tuple[str, str]]:
        """(keys, what) rows for the help overlay, keys of one action together."""
        by_action: dict[str, list[str]] = {}
        for (mods, name), action in self.bindings.items():
            if action == "none":
                continue
            label = "+".join(sorted(mods) + [name])
            by_action.setdefault(action, []).append(label)
        rows = []
        for action, keys in by_action.items():
            base, _, arg = action.partition(":")
            what = DESCRIPTIONS.get(base, base)
            if action in DESCRIPTIONS:
                what = DESCRIPTIONS[action]
            elif arg:
                what = f"{what} {arg}" + (" s" if base == "seek" else "")
            rows.append((" / ".join(keys), what))
        return rows
