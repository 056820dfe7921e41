"""A mixin that lets callers wait for an input source's status to change, without polling.

The base InputSource records its status (connecting, connected, lost, closed), message and
loss count but offers no way to wait for them. Tests of unplugging and the CLI's ``devices``
and ``simulate`` commands need to know when a source has connected or noticed a loss; this
mixin wraps ``_set_status`` with a condition variable so they can block on it with a timeout
instead of sleeping.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable


class WaitableStatus:
    """Mix into an InputSource subclass (before InputSource) to get the ``wait_*`` methods."""

    def _condition(self) -> threading.Condition:
        return self.__dict__.setdefault("_status_changed", threading.Condition())

    def _set_status(self, status: str, message: str = "") -> None:
        cond = self._condition()
        super()._set_status(status, message)
        with cond:
            cond.notify_all()

    def wait_until(self, predicate: Callable[[], bool], timeout: float = 2.0) -> bool:
        """Block until ``predicate()`` holds after a status change; False after ``timeout``."""
        cond = self._condition()
        deadline = time.monotonic() + timeout
        with cond:
            while not predicate():
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                cond.wait(remaining)
            return True

    def wait_status(self, *statuses: str, timeout: float = 2.0) -> bool:
        """Block until the status is one of ``statuses``."""
        return self.wait_until(lambda: self.status in statuses, timeout)

    def wait_message(self, timeout: float = 2.0) -> bool:
        """Block until the source has said why it is not connected (or has connected)."""
        return self.wait_until(lambda: bool(self.message) or self.status == "connected", timeout)

    def wait_losses(self, count: int, timeout: float = 2.0) -> bool:
        """Block until the source has counted ``count`` losses."""
        return self.wait_until(lambda: self.losses >= count, timeout)
