"""The mapping engine on hand-made events and a fake clock: targets, ranges, channels, devices,
combining, actions, outside changes, smoothing, envelopes, encoders, device loss and feedback."""

import pytest

from puppeteer import resources
from puppeteer.inputs.events import ControlEvent
from puppeteer.mapping.engine import MappingEngine
from puppeteer.mapping.loader import parse_mapping
from tests.inputs_support import cc_event, note_event

NANO = "nanoKONTROL2 (test)"


def engine_for(state, text, path="t.toml"):
    return MappingEngine(state, parse_mapping(text, path, state.space))


def test_one_fader_drives_both_zygomatic_majors(state):
    e = engine_for(state, '[[map]]\ncontrol = "cc:1:0"\ntargets = ["zygomatic_major_left", "zygomatic_major_right"]\n')
    e.step([cc_event("cc:1:0", 100)], 1.0)
    assert state.get("zygomatic_major_left") == state.get("zygomatic_major_right") == pytest.approx(100 / 127)


def test_default_output_is_the_target_range_and_out_overrides(state):
    gaze = state.space.control("gaze_x")
    e = engine_for(state, '[[map]]\ncontrol = "cc:1:1"\ntarget = "gaze_x"\n'
                          '[[map]]\ncontrol = "cc:1:2"\ntarget = "jaw_open"\nout = [0.2, 0.6]\ninvert = true\n')
    e.step([cc_event("cc:1:1", 0), cc_event("cc:1:2", 127)], 1.0)
    assert state.get("gaze_x") == gaze.low
    assert state.get("jaw_open") == pytest.approx(0.2)            # inverted: the top gives out's low


def test_channel_filter_and_any_channel(state):
    e = engine_for(state, '[[map]]\ncontrol = "cc:1:7"\nchannel = 2\ntarget = "jaw_open"\n'
                          '[[map]]\ncontrol = "cc:1:8"\nchannel = "any"\ntarget = "mentalis"\n')
    e.step([cc_event("cc:1:7", 90), cc_event("cc:5:8", 50)], 1.0)
    assert state.get("jaw_open") == 0.0 and state.get("mentalis") == pytest.approx(50 / 127)
    e.step([cc_event("cc:2:7", 90)], 1.1)
    assert state.get("jaw_open") == pytest.approx(90 / 127)
    assert e.stats["unmatched"] == 1


def test_device_selector_by_profile(state):
    e = engine_for(state, '[[map]]\ndevice = "midimix"\ncontrol = "fader1"\ntarget = "jaw_open"\n')
    address = e.bindings[0].spec.address
    e.step([cc_event(address, 80, device=NANO)], 1.0)
    assert state.get("jaw_open") == 0.0
    e.step([cc_event(address, 80, device="MIDI Mix:MIDI Mix MIDI 1 24:0")], 1.1)
    assert state.get("jaw_open") == pytest.approx(80 / 127)


@pytest.mark.parametrize("mode", ["max", "sum", "latest"])
def test_combine_modes(state, mode):
    text = "".join(f'[[map]]\ncontrol = "cc:1:{n}"\ntarget = "procerus"\ncombine = "{mode}"\n' for n in (1, 2))
    e = engine_for(state, text)
    a, b = 90, 60
    e.step([cc_event("cc:1:1", a), cc_event("cc:1:2", b)], 1.0)
    expected = {"max": max(a, b) / 127, "sum": min(1.0, (a + b) / 127), "latest": b / 127}[mode]
    assert state.get("procerus") == pytest.approx(expected)


def test_actions_go_to_registered_callbacks(state):
    e = engine_for(state, '[[map]]\ncontrol = "cc:1:41"\naction = "preset:smile"\n'
                          '[[map]]\ncontrol = "cc:1:42"\naction = "record"\n'
                          '[[map]]\ncontrol = "cc:1:43"\naction = "neutral"\n')
    got = []
    e.on_action("preset", lambda arg, ev: got.append((arg, ev.control)))
    e.on_action("neutral", lambda arg, ev: 1 / 0)
    e.step([cc_event("cc:1:41", 127), cc_event("cc:1:41", 127), cc_event("cc:1:41", 0),
            cc_event("cc:1:41", 127), cc_event("cc:1:42", 127), cc_event("cc:1:43", 127)], 1.0)
    assert got == [("smile", "cc:1:41")] * 2                # a repeated 127 is not a new press
    assert e.unhandled_actions["record"] == 1 and e.stats["action_errors"] == 1


def test_pickup_after_an_outside_change_does_not_jump(state):
    e = engine_for(state, '[[map]]\ncontrol = "cc:1:0"\ntarget = "jaw_open"\ntakeover = "pickup"\n')
    e.step([cc_event("cc:1:0", 0), cc_event("cc:1:0", 20)], 1.0)
    assert state.get("jaw_open") == pytest.approx(20 / 127)
    preset = 0.8
    state.set("jaw_open", preset)                            # a preset, the panel or a take
    e.step([cc_event("cc:1:0", 30)], 1.1)
    assert state.get("jaw_open") == preset
    e.step([cc_event("cc:1:0", 110)], 1.2)                    # crossed 0.8: picked up
    assert state.get("jaw_open") == pytest.approx(110 / 127)


def test_smoothing_settles_over_frames_without_new_events(state):
    e = engine_for(state, '[[map]]\ncontrol = "cc:1:0"\ntarget = "jaw_open"\nsmoothing = true\n')
    e.step([cc_event("cc:1:0", 0)], 0.0)
    e.step([cc_event("cc:1:0", 127)], 0.01)
    first = state.get("jaw_open")
    assert 0.0 < first < 1.0
    levels = []
    for i in range(2, 120):
        e.step([], i / 60)
        levels.append(state.get("jaw_open"))
    assert all(b >= a for a, b in zip(levels, levels[1:]))
    assert levels[-1] == pytest.approx(1.0, abs=1e-3)


def test_slew_limits_the_rate_of_a_button(state):
    rate = 4.0
    e = engine_for(state, f'[[map]]\ncontrol = "note:1:36"\ntarget = "jaw_open"\nslew = {rate}\nvelocity = false\n')
    e.step([note_event("note:1:36", 100)], 0.0)
    e.step([], 0.1)
    assert state.get("jaw_open") == pytest.approx(rate * 0.1)


def test_note_trigger_envelope_with_velocity(state):
    a, h, r = 0.05, 0.2, 0.2
    e = engine_for(state, f'[[map]]\ncontrol = "note:10:36"\ntarget = "expression:surprise"\n'
                          f'mode = "trigger"\nattack = {a}\nhold = {h}\nrelease = {r}\n')
    vel = 64
    e.step([note_event("note:10:36", vel)], 0.0)
    e.step([note_event("note:10:36", 0)], 0.01)             # a short strike still plays out
    e.step([], a + h / 2)
    assert state.get("expression:surprise") == pytest.approx(vel / 127)
    e.step([], a + h + r / 2)
    assert state.get("expression:surprise") == pytest.approx(vel / 127 / 2)
    e.step([], a + h + r + 0.1)
    assert state.get("expression:surprise") == 0.0


def test_relative_encoder_starts_from_the_face(state):
    step = 0.02
    e = engine_for(state, f'[[map]]\ncontrol = "cc:1:16"\ntarget = "mentalis"\nmode = "relative"\n'
                          f'encoding = "binary_offset"\nstep = {step}\n')
    state.set("mentalis", 0.5)
    e.step([cc_event("cc:1:16", 64 + 3)], 1.0)
    assert state.get("mentalis") == pytest.approx(0.5 + 3 * step)
    e.step([ControlEvent("d", "cc:1:16", 0, -1.0, 1.1, "nrpn", relative=True)], 1.1)
    assert state.get("mentalis") == pytest.approx(0.5 + 2 * step)


class FakeSource:
    def __init__(self, devices):
        self.devices = dict(devices)
        self.sent = []

    def device_status(self):
        return dict(self.devices)

    def send_feedback(self, device, control, value):
        self.sent.append((device, control, value))
        return True


@pytest.mark.parametrize("policy", ["hold", "neutral"])
def test_device_loss_holds_or_eases_to_neutral(state, policy):
    ease = 0.5
    e = engine_for(state, f'[[map]]\ncontrol = "cc:1:0"\ntarget = "jaw_open"\non_lost = "{policy}"\nease = {ease}\n')
    src = FakeSource({NANO: "connected"})
    e.attach(src)
    e.step([cc_event("cc:1:0", 127, device=NANO)], 0.0)
    src.devices[NANO] = "lost"
    e.step([], 1.0)
    e.step([], 1.0 + ease / 2)
    half = state.get("jaw_open")
    e.step([], 1.0 + ease * 2)
    if policy == "hold":
        assert half == state.get("jaw_open") == 1.0
    else:
        assert half == pytest.approx(0.5, abs=0.05) and state.get("jaw_open") == 0.0


def test_feedback_follows_the_face_but_not_the_hand(state):
    e = engine_for(state, '[[map]]\ncontrol = "cc:1:16"\ntarget = "jaw_open"\nfeedback = true\ncurve = "gamma"\ngamma = 2.0\n')
    src = FakeSource({NANO: "connected"})
    e.attach(src)
    e.step([cc_event("cc:1:16", 100, device=NANO)], 1.0)
    e.step([], 2.0)
    assert src.sent == []                                   # the knob already shows this value
    state.set("jaw_open", 0.25)                             # a preset moves the face
    e.step([], 3.0)
    (device, control, value), = src.sent
    assert (device, control) == (NANO, "cc:1:16")
    assert value == pytest.approx(round(0.25 ** 0.5 * 127) / 127)   # where the knob would give 0.25
    e.step([cc_event("cc:1:16", 10, device=NANO)], 3.01)
    state.set("jaw_open", 0.9)
    e.step([], 3.1)
    assert len(src.sent) == 1                               # hands on the knob: no feedback


def test_a_bad_reload_keeps_the_previous_mapping(state, tmp_path):
    path = tmp_path / "m.toml"
    path.write_text('[[map]]\ncontrol = "cc:1:0"\ntarget = "jaw_open"\n')
    e = MappingEngine(state)
    assert e.try_load(path) is None
    path.write_text('[[map]]\ncontrol = "cc:1:0"\ntarget = "jaw_opn"\n')
    error = e.try_load(path)
    assert error.startswith(f"{path}:3:") and "jaw_open" in error
    e.step([cc_event("cc:1:0", 127)], 1.0)
    assert state.get("jaw_open") == 1.0


def test_several_files_play_together_and_conflicts_are_refused(state, tmp_path):
    a, b, c = (tmp_path / n for n in ("a.toml", "b.toml", "c.toml"))
    a.write_text('device = "nanokontrol2"\n[[map]]\ncontrol = "fader1"\ntarget = "jaw_open"\n')
    b.write_text('device = "midimix"\n[[map]]\ncontrol = "fader1"\ntarget = "mentalis"\ncombine = "max"\n')
    c.write_text('[[map]]\ncontrol = "cc:1:9"\ntarget = "mentalis"\ncombine = "sum"\n')
    e = MappingEngine(state)
    e.load(a, b)
    assert e.mapping.files == (a, b)
    e.step([cc_event(e.bindings[0].spec.address, 127, device=NANO),
            cc_event(e.bindings[1].spec.address, 64, device="MIDI Mix")], 1.0)
    assert state.get("jaw_open") == 1.0 and state.get("mentalis") == pytest.approx(64 / 127)
    error = e.try_load(a, b, c)
    assert error.startswith(f"{c}:1:") and f"in {b}:2" in error and e.mapping.files == (a, b)


def test_loading_no_mapping_file_is_a_clear_error_and_keeps_the_mapping(state):
    engine = MappingEngine(state)
    engine.load(resources.config_path("mappings", "nanokontrol2.toml"))
    before = engine.mapping
    with pytest.raises(TypeError, match="at least one mapping file"):
        engine.load()
    assert engine.mapping is before
