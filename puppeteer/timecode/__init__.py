"""SMPTE timecode and MIDI Time Code: when a take happened, in the units editors and DAWs sync by.

``smpte``: timecodes at 24, 25, 29.97 drop-frame and 30 fps, to and from frame numbers and
seconds. ``mtc``: MIDI Time Code's quarter-frame and full-frame messages, a sender that lets a
DAW follow a take (``play --mtc-out``) and a reader that follows a DAW (``play --chase-mtc``,
``record --chase-mtc``). Below the inputs and takes packages: it knows nothing of either.
"""
