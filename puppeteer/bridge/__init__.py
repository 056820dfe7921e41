"""The face as a bridge to other programs: frame hooks that send every frame's face to avatar
apps over VMC and to patches as OSC, opened from output URLs (``urls.py``, ``open.py``).

An output is a frame hook (``on_frame(frame)``, ``close()``) on the one frame loop, so live
performance and playback send the same thing. It reads ``frame.state`` and ``frame.time`` only
and imports nothing above ``face``.
"""
