"""Serial slider boxes through pyserial: packetizers for deej lines, plain numbers, a framed
binary protocol and Firmata analog reports; profiles, port discovery, the adapter, and a
pseudo-terminal simulator. Start with ``adapter.SerialSource``."""
