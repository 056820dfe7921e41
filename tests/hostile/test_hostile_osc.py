"""The documented OSC address space drives the face with no mapping; malformed names change nothing."""

import pytest
from pythonosc.udp_client import SimpleUDPClient

from puppeteer.inputs.events import EventQueue
from puppeteer.inputs.osc.addresses import direct_target
from puppeteer.inputs.osc.server import OscSource
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.loader import parse_mapping


def send_and_step(engine, messages):
    queue = EventQueue()
    src = OscSource(queue, port=0)
    with src:
        assert src.bound.wait(2.0)
        client = SimpleUDPClient(*src.address)
        for address, args in messages:
            client.send_message(address, args)
        events = []
        while len(events) < sum(len(a) if isinstance(a, list) else 1 for _, a in messages) and queue.wait(2.0):
            events.extend(queue.drain())
    engine.step(events, 1.0)
    return events


def test_documented_addresses_work_without_a_mapping(state):
    engine = MappingEngine(state)
    send_and_step(engine, [("/puppeteer/jaw", 0.7), ("/puppeteer/gaze", [0.5, -0.5]),
                           ("/puppeteer/control/mentalis", 0.4), ("/puppeteer/expression/happiness", 0.9),
                           ("/puppeteer/au/12", 0.6)])
    assert state.get("jaw_open") == pytest.approx(0.7)
    assert state.get("gaze_x") == pytest.approx(0.5) and state.get("gaze_y") == pytest.approx(-0.5)
    assert state.get("mentalis") == pytest.approx(0.4)
    assert state.expressions["happiness"] == pytest.approx(0.9)
    au12 = next(a for a in state.space.action_units if a.removeprefix("AU").lstrip("0") == "12")
    assert state.action_units[au12] == pytest.approx(0.6)
    assert engine.direct.stats["written"] == 6 and engine.stats["unmatched"] == 0


@pytest.mark.parametrize("address", ["/puppeteer/au/x12", "/puppeteer/au/12.5", "/puppeteer/au/\u0661\u0662",
                                     "/puppeteer/au/99999", "/puppeteer/au/-3", "/puppeteer/muscle/a/b",
                                     "/puppeteer/nothing"])
def test_malformed_direct_names_are_refused(address):
    assert direct_target(address, 0.5) is None


def test_unknown_names_change_nothing_and_are_counted(state):
    engine = MappingEngine(state)
    before = state.copy().as_dict()
    send_and_step(engine, [("/puppeteer/au/x12", 1.0), ("/puppeteer/muscle/nose_hair", 1.0), ("/puppeteer/au/77", 1.0)])
    assert state.as_dict() == before
    assert engine.direct.stats["malformed"] == 1 and engine.direct.stats["unknown"] == 2


def test_a_mapping_that_binds_a_direct_address_wins(state):
    mapping = parse_mapping('[[map]]\ncontrol = "/puppeteer/jaw"\ntarget = "mentalis"\n', "m.toml", state.space)
    engine = MappingEngine(state, mapping)
    send_and_step(engine, [("/puppeteer/jaw", 0.8)])
    assert state.get("mentalis") == pytest.approx(0.8) and state.get("jaw_open") == 0.0
