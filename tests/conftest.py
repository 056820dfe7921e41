"""Shared fixtures: where the test recordings live."""

from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data"


@pytest.fixture
def hid_data() -> Path:
    return DATA / "hid"


class FaceDriver:
    """A stand-in for the mapping layer in integration tests: routes controls to face targets.

    ``routes`` maps (device, control) to a target; a routed event sets the target to the event's
    normalised value scaled to the target's range. Unknown targets are counted, as the mapping
    layer does, rather than raised.
    """

    def __init__(self, routes: dict[tuple[str, str], str]) -> None:
        from puppeteer.face.controls import FaceState
        self.state = FaceState()
        self.routes = routes
        self.unknown = 0

    def apply(self, events) -> None:
        from puppeteer.errors import UserError
        for e in events:
            target = self.routes.get((e.device, e.control))
            if target is None:
                continue
            low = self.state.space.control(target).low if ":" not in target else 0.0
            try:
                self.state.set(target, low + e.value * (1.0 - low))
            except UserError:
                self.unknown += 1


@pytest.fixture
def face_driver():
    return FaceDriver
