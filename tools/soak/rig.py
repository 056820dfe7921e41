"""The soak's show: three simulated devices at high rates, each with a copy of its mapping.

- MIDI: a simulated nanoKONTROL2 (``sim:``) doing a seeded random walk at 1,000 messages a
  second, read by the real MIDI adapter on the simulated mido backend;
- serial: a simulated 8-slider box on a pseudo-terminal sending framed binary at 500 frames a
  second (every slider in every frame; two of them moving at a time, as under two hands), read
  by the real serial adapter through pyserial;
- HID: the DualShock 4 demo recording (50 reports a second) replayed five times faster, 250
  reports a second, read by the real HID adapter through the replay backend.

The mappings are copies in the run folder (the shipped files are never touched), because one
fault replaces a mapping file with a broken one; a binding to the ``record`` action is left
out of the copies so that no controller can stop the take the soak checks.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from puppeteer import resources

MIDI_RATE, SERIAL_RATE, HID_RATE = 1000, 500, 250
TICK = 0.004               # the simulated MIDI and serial devices send in 4 ms packets (USB-like)
DEMO_HID_RATE = 50          # reports a second in devices/recordings/dualshock4-demo.txt


@dataclass(frozen=True)
class SoakDevice:
    label: str
    kind: str          # midi, serial, hid
    url: str
    mapping: str       # file name of the mapping copy in the run folder
    shipped: Path      # the mapping it is copied from
    rate: int          # units a second


def devices(seed: int = 7) -> list[SoakDevice]:
    recording = resources.device_path("recordings", "dualshock4-demo.txt")
    return [
        SoakDevice("midi", "midi", f"sim:nanokontrol2?pattern=random&rate={MIDI_RATE}&seed={seed}&tick={TICK}",
                   "midi.toml", resources.config_path("shows", "demo-nanokontrol2.toml"), MIDI_RATE),
        SoakDevice("serial", "serial", f"sim:sliders?protocol=framed&pattern=hands&rate={SERIAL_RATE}&tick={TICK}",
                   "serial.toml", resources.config_path("mappings", "sliderbox8.toml"), SERIAL_RATE),
        SoakDevice("hid", "hid", f"hidreplay:{recording}?speed={HID_RATE / DEMO_HID_RATE:g}&loop=1",
                   "hid.toml", resources.config_path("mappings", "dualshock4.toml"), HID_RATE),
    ]


def without_record_action(text: str) -> str:
    """The mapping text minus any ``[[map]]`` table whose action is ``record``."""
    blocks = re.split(r"(?m)^(?=\[\[map\]\])", text)
    return "".join(b for b in blocks if not re.search(r'(?m)^action\s*=\s*"record"', b))


def write_show(folder: Path, takes: Path, size: tuple[int, int], msaa: int, fps: float,
               seed: int = 7) -> Path:
    """Write the soak's show and mapping copies into ``folder``; the show's path."""
    folder.mkdir(parents=True, exist_ok=True)
    parts = [f'''title = "soak"

[window]
size = "{size[0]}x{size[1]}"
msaa = {msaa}
fps = {fps:g}
''']
    for dev in devices(seed):
        (folder / dev.mapping).write_text(without_record_action(dev.shipped.read_text(encoding="utf-8")),
                                          encoding="utf-8")
        parts.append(f'''
[[device]]
url = "{dev.url}"
mapping = "{dev.mapping}"
label = "{dev.label}"
''')
    parts.append(f'''
[record]
folder = "{takes}"

[overlay]
visible = true

[blink]
auto = true
seed = {seed}
''')
    path = folder / "soak.toml"
    path.write_text("".join(parts), encoding="utf-8")
    return path
