"""One path from a face state to a frame, shared by every command that shows the face.

``compose.py`` poses a face state and draws a posed face (the frame composer); ``loop.py`` is
the frame loop around it (input -> mappings -> state sources -> pose -> draw -> hooks) with its
plug-ins: ``clock.py`` (wall clock or a fixed step), ``surface.py`` (window, offscreen),
``types.py`` (the frame and the Protocols of the loop's seams; ``frame.py`` re-exports them), ``readback.py`` (pixels read
one frame late, for exports). Live performance, playback, export and recording differ in their
clock, surface, sources and hooks only. This package sits above face, inputs, mapping and
render, and below takes, app and cli, so takes and app both build on it without importing
each other.
"""
