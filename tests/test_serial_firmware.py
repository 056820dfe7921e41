"""The Arduino sketch and the Python reader agree on the framed protocol's constants."""

import re

from puppeteer import resources
from puppeteer.inputs.serial.framed import SYNC, crc8
from puppeteer.inputs.serial.profile import get

SKETCH = resources.device_path("firmware", "sliderbox8", "sliderbox8.ino")


def constant(name: str, text: str) -> str:
    return re.search(rf"\b{name}\s*=\s*([^;]+);", text).group(1).strip()


def test_sketch_constants_match_reader_and_profile():
    text = SKETCH.read_text()
    profile = get("sliderbox8")
    assert int(constant("SYNC", text), 16) == SYNC
    assert int(constant("CHANNELS", text)) == profile.channels
    assert f"Serial.begin({profile.baud})" in text
    assert "^ 0x07" in text and "uint8_t crc = 0;" in text  # CRC-8/SMBUS, as crc8() below
    assert crc8(b"123456789") == 0xF4
