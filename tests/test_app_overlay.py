"""How the overlay names controls: the mapping's label, else the control as the mapping writes
it, else the profile's name for a MIDI address, else the raw address."""

from puppeteer.app.gui.overlay import ControlLabels, control_label
from puppeteer.face.controls import FaceState
from puppeteer.mapping.engine import MappingEngine


def test_labels_follow_the_mapping(tmp_path, space):
    (tmp_path / "m.toml").write_text('device = "nanokontrol2"\n\n[[map]]\ncontrol = "fader1"\n'
                                     'target = "jaw_open"\nlabel = "JAW"\n\n[[map]]\ncontrol = "fader2"\n'
                                     'target = "mentalis"\n')
    engine = MappingEngine(FaceState(space))
    engine.load(tmp_path / "m.toml")
    labels = ControlLabels()
    port = "nanoKONTROL2 (simulated)"
    assert labels(engine, port, "cc:1:0").startswith("JAW")
    assert labels(engine, port, "cc:1:1").startswith("fader2")
    assert labels(engine, port, "cc:1:2").startswith("fader3")            # unmapped: the profile's name
    assert labels(engine, "Other Synth", "cc:1:0").startswith("cc:1:0")   # not this mapping's device
    assert control_label("sliderbox8", "3") == "3  (sliderbox8)"
    (tmp_path / "m.toml").write_text('device = "nanokontrol2"\n\n[[map]]\ncontrol = "fader1"\n'
                                     'target = "jaw_open"\nlabel = "MOUTH"\n')
    engine.load(tmp_path / "m.toml")
    assert labels(engine, port, "cc:1:0").startswith("MOUTH")             # rebuilt on reload
