"""The frame pipeline: what a frame is and the seams the frame loop is assembled from.

``types`` holds the contract (Frame and the Protocols for the surface, the clock, state sources,
frame hooks and the mapping engine); it imports nothing above ``face`` and ``inputs``, so every
layer may name these types. The loop itself is ``puppeteer.app.loop``.
"""
