"""puppeteer: perform a muscle-based 3D face live with hardware controllers.

The face model follows Bui, Heylen and Nijholt (2003), which extends Keith Waters' vector muscle
model. Subpackages, lowest first (each imports only those below it; ``tests/test_layers.py``):
``configfile`` (TOML reading), ``face`` (mesh, rig, solver), ``inputs`` (controller adapters),
``mapping`` (control events -> face state), ``render`` (moderngl drawing), ``pipeline`` (the
frame composer and frame loop), ``takes`` (record, play, export), ``app`` (the live app),
``cli`` (the ``puppeteer`` command).
"""

__version__ = "0.1.0"
