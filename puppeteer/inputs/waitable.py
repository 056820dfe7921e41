"""Named waits for an input source's status, on top of ``InputSource.wait_until``.

Tests of unplugging and the CLI's ``devices`` and ``simulate`` commands need to know when a
source has connected, said why it cannot, or noticed a loss; these helpers block on the base
class's condition (notified on every status change) with a timeout instead of sleeping.
"""

from __future__ import annotations

from typing import Callable, Protocol


class _Status(Protocol):
    """What the helpers read: InputSource's status, message, losses and its condition wait."""

    status: str
    message: str
    losses: int

    def wait_until(self, predicate: Callable[[], bool], timeout: float) -> bool: ...


class WaitableStatus:
    """Mix into an InputSource subclass (before InputSource) to get the ``wait_*`` helpers."""

    def wait_status(self: _Status, *statuses: str, timeout: float = 2.0) -> bool:
        """Block until the status is one of ``statuses``; False after ``timeout``."""
        return self.wait_until(lambda: self.status in statuses, timeout)

    def wait_message(self: _Status, timeout: float = 2.0) -> bool:
        """Block until the source has said why it is not connected (or has connected)."""
        return self.wait_until(lambda: bool(self.message) or self.status == "connected", timeout)

    def wait_losses(self: _Status, count: int, timeout: float = 2.0) -> bool:
        """Block until the source has counted ``count`` losses."""
        return self.wait_until(lambda: self.losses >= count, timeout)
