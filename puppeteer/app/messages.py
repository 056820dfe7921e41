"""On-screen messages: what the performer must know now (device lost, bad config, recording).

A message has a *key* so that a condition that persists (a broken show file, a device that is
gone) is one line that is replaced or cleared when the condition changes, not a flood; passing
news (a screenshot was saved) expires after a few seconds. Every message is also logged, so a
headless run keeps the story.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

log = logging.getLogger("puppeteer.live")

LEVELS = ("info", "warning", "error")


@dataclass
class Message:
    key: str
    text: str
    level: str
    since: float
    until: float | None     # None: stays until cleared


class Messages:
    """Keyed, expiring messages for the overlay; ``lines()`` is what to show now."""

    ttl = 4.0

    def __init__(self, clock=time.monotonic, limit: int = 8) -> None:
        self._clock = clock
        self._items: dict[str, Message] = {}
        self.limit = limit

    def say(self, text: str, level: str = "info", key: str | None = None,
            sticky: bool = False, ttl: float | None = None) -> None:
        """Show ``text``; a message with the same key replaces the old one."""
        if level not in LEVELS:
            raise ValueError(f"unknown message level {level!r}; valid: {', '.join(LEVELS)}")
        key = key or text
        now = self._clock()
        old = self._items.get(key)
        if old is None or old.text != text:
            getattr(log, "warning" if level == "warning" else level)("%s", text)
        until = None if sticky else now + (self.ttl if ttl is None else ttl)
        self._items[key] = Message(key, text, level, old.since if old and old.text == text else now, until)

    def clear(self, key: str) -> bool:
        return self._items.pop(key, None) is not None

    def has(self, key: str) -> bool:
        self._expire()
        return key in self._items

    def get(self, key: str) -> Message | None:
        self._expire()
        return self._items.get(key)

    def lines(self) -> list[Message]:
        """Current messages, sticky and errors first, newest first within a level; at most
        ``limit``."""
        self._expire()
        rank = {"error": 0, "warning": 1, "info": 2}
        items = sorted(self._items.values(), key=lambda m: (m.until is not None, rank[m.level], -m.since))
        return items[: self.limit]

    def _expire(self) -> None:
        now = self._clock()
        for key in [k for k, m in self._items.items() if m.until is not None and m.until <= now]:
            del self._items[key]
