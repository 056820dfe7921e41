"""OSC over UDP (python-osc's parser): the documented /puppeteer/ address space and free
addresses as generic controls. Start with ``server.OscSource``."""
