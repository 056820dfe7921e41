"""puppeteer: perform a muscle-based 3D face live with hardware controllers.

The face model follows Bui, Heylen and Nijholt (2003), which extends Keith Waters' vector muscle
model. Subpackages: ``face`` (mesh, rig, solver), ``render`` (moderngl drawing), ``inputs``
(controller adapters and the mapping layer), ``cli`` (the ``puppeteer`` command).
"""

__version__ = "0.1.0"
