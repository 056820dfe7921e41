"""Takes: recording a performance, playing it back, and moving it in and out of other tools.

A take is a JSON Lines file (``docs/takes.md``, ``format.py``) holding both the raw control
events (so a take can be remapped later) and the face state of every frame (so playback is
exact). ``writer.py`` appends to it crash-safely from a thread of its own, ``recorder.py`` is the
frame hook that feeds it, ``reader.py`` loads what a killed process left, ``player.py`` samples a
take deterministically as a state source, ``transport.py`` is the play/pause/seek/loop/speed
clock (the project's one transport, with the commands the app's actions call), ``overdub.py``
builds the player and transport the live app plays under live input (a show's ``[take]``), and
``playback.py`` is ``puppeteer play``: the live app with a take and no devices. Imports and exports: OpenFace 2 CSV in (``openface.py``), CSV out (``csvfile.py``),
Standard MIDI Files both ways (``midifile.py``), video and PNG frames out (``render.py``,
``video.py``).
"""
