"""A mixin that lets callers wait for an input source's status to change, without polling.

The base InputSource records its status (connecting, connected, lost, closed) but offers no way
to wait for it. Tests of unplugging and the ``puppeteer devices``/``simulate`` commands need to
know when a source has connected or noticed a loss; this mixin wraps ``_set_status`` with a
condition variable so they can block on it with a timeout instead of sleeping.
"""

from __future__ import annotations

import threading
import time


class WaitableStatus:
    """Mix into an InputSource subclass (before InputSource) to get ``wait_status``."""

    _status_changed: threading.Condition

    def _set_status(self, status: str, message: str = "") -> None:
        cond = self.__dict__.setdefault("_status_changed", threading.Condition())
        super()._set_status(status, message)
        with cond:
            cond.notify_all()

    def wait_status(self, *statuses: str, timeout: float = 2.0) -> bool:
        """Block until the status is one of ``statuses``; False if ``timeout`` passes first."""
        cond = self.__dict__.setdefault("_status_changed", threading.Condition())
        deadline = time.monotonic() + timeout
        with cond:
            while self.status not in statuses:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                cond.wait(remaining)
            return True

    def wait_losses(self, count: int, timeout: float = 2.0) -> bool:
        """Block until the source has counted ``count`` losses."""
        cond = self.__dict__.setdefault("_status_changed", threading.Condition())
        deadline = time.monotonic() + timeout
        with cond:
            while self.losses < count:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                cond.wait(remaining)
            return True
