"""The simulated devices are an ordinary mido backend: mido's own API opens and reads them."""

import mido
import pytest

from puppeteer.inputs.midi.backend import SIM


def test_mido_loads_the_backend_by_module_name_and_lists_devices(sim):
    sim.plug("Sim In Only", output=False)
    sim.plug("Sim Both")
    b = mido.Backend(SIM)
    assert sorted(b.get_input_names()) == ["Sim Both", "Sim In Only"]
    assert b.get_output_names() == ["Sim Both"]
    assert b.get_ioport_names() == ["Sim Both"]


def test_poll_and_callback_inputs_both_get_parsed_bytes(sim):
    dev = sim.plug("Sim Both")
    b = mido.Backend(SIM)
    got = []
    with b.open_input("Sim Both") as polled, b.open_input("Sim Both", callback=got.append):
        dev.send_bytes(bytes([0x91, 60, 100, 61, 0]))            # running status
        assert [m.note for m in polled.iter_pending()] == [60, 61]
        assert [(m.channel, m.velocity) for m in got] == [(1, 100), (1, 0)]
    dev.send_bytes(bytes([0x90, 1, 1]))                          # closed ports hear nothing
    assert len(got) == 2


def test_outputs_reach_the_device_until_it_is_unplugged(sim):
    dev = sim.plug("Sim Both")
    with mido.Backend(SIM).open_output("Sim Both") as out:
        out.send(mido.Message("control_change", control=3, value=4))
        assert dev.received[-1].value == 4
        dev.unplug()
        with pytest.raises(OSError, match="gone"):
            out.send(mido.Message("control_change", control=3, value=5))


def test_unknown_port_and_virtual_ports_are_refused(sim):
    b = mido.Backend(SIM)
    with pytest.raises(OSError, match="unknown port"):
        b.open_input("Nope")
    sim.plug("Sim Both")
    with pytest.raises(OSError, match="virtual"):
        b.open_input("X", virtual=True)
