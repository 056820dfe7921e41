"""MIDI learn: arm, move, bound, written back with the user's comments and layout intact."""

import pytest
import tomlkit

from puppeteer.errors import UserError
from puppeteer.inputs import profiles
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.learn import Learner
from tests.inputs_support import cc_event, note_event

NANO_PORT = "nanoKONTROL2:nanoKONTROL2 MIDI 1 20:0"
USER_FILE = """\
# My show mapping -- keep this comment!
device = "nanokontrol2"

[defaults]
takeover = "jump"   # no soft takeover tonight

# the smile
[[map]]
control = "fader1"
targets = ["zygomatic_major_left", "zygomatic_major_right"]

[[map]]
control = "knob1"     # brow
target = "frontalis_outer_left"
"""


@pytest.fixture
def learning(state, tmp_path):
    path = tmp_path / "show.toml"
    path.write_text(USER_FILE)
    engine = MappingEngine(state)
    engine.load(path)
    return engine, Learner(engine), path


def test_learn_binds_the_control_that_moves_past_the_threshold(learning):
    engine, learner, path = learning
    nano = profiles.get("nanokontrol2")
    fader3, knob5 = nano.address_of("fader3"), nano.address_of("knob5")
    learner.arm("jaw_open")
    start = 40
    small = round(learner.threshold * 127 / 2)
    engine.step([cc_event(knob5, start, device=NANO_PORT), cc_event(knob5, start + small, device=NANO_PORT),
                 cc_event(fader3, start, device=NANO_PORT)], 1.0)
    assert learner.armed                                     # jitter is not a move
    engine.step([cc_event(fader3, start + 2 * small + 1, device=NANO_PORT)], 1.1)
    assert not learner.armed and learner.last.control == "fader3"
    text = path.read_text()
    assert text.startswith(USER_FILE)                        # every comment and line kept
    doc = tomlkit.parse(text)
    assert dict(doc["map"][-1]) == {"control": "fader3", "target": "jaw_open"}   # device implied by the file
    assert engine.mapping.bindings[-1].address == fader3      # the engine reloaded it
    engine.step([cc_event(fader3, 127, device=NANO_PORT)], 1.2)
    assert engine.state.get("jaw_open") == 1.0


def test_learning_an_existing_target_rebinds_it_in_place(learning):
    engine, learner, path = learning
    pad = "note:10:36"
    learner.arm("frontalis_outer_left")
    engine.step([note_event(pad, 100, device="Some Pads")], 1.0)
    text = path.read_text()
    assert "# brow" in text and text.count("[[map]]") == 2
    entry = tomlkit.parse(text)["map"][1]
    assert (entry["control"], entry["device"]) == (pad, "Some Pads")    # no profile: port and address


def test_learn_an_action_and_prefer_a_fourteen_bit_pair(learning):
    engine, learner, path = learning
    learner.arm(action="record")
    engine.step([cc_event("cc:1:4", 0, device="Fine Box"), cc_event("cc14:1:4", 0, device="Fine Box")], 1.0)
    engine.step([cc_event("cc:1:4", 100, device="Fine Box")], 1.1)
    entry = tomlkit.parse(path.read_text())["map"][-1]
    assert (entry["control"], entry["action"]) == ("cc14:1:4", "record")


def test_arming_checks_names_and_needs_a_file(learning, state):
    engine, learner, _ = learning
    with pytest.raises(UserError, match="did you mean jaw_open"):
        learner.arm("jaw_opn")
    with pytest.raises(UserError, match="did you mean record"):
        learner.arm(action="recrod")
    with pytest.raises(UserError, match="needs a mapping file"):
        Learner(MappingEngine(state)).arm("jaw_open")


def test_an_unwritable_file_is_reported_not_raised(learning):
    engine, learner, path = learning
    path.write_text(USER_FILE + "\nbroken = = 1\n")            # the user broke the file meanwhile
    learner.arm("jaw_open")
    engine.step([note_event("note:1:1", 90, device=NANO_PORT)], 1.0)
    assert learner.error and "TOML" in learner.error
    assert engine.mapping.bindings[0].control == "fader1"      # the previous mapping still plays
