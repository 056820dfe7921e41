"""HID game pads and joysticks through hidapi: report-descriptor parsing, report decoding,
profiles with friendly names, stick and trigger shaping, and a replay backend for
hid-recorder files. Start with ``adapter.HidSource``."""
