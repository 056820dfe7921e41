"""The mapping layer: control events -> face-state changes, app actions and controller feedback.

Small modules, one stage each: ``curves`` (ranges, dead zones, curves), ``filters`` (hysteresis,
one-euro, slew), ``takeover``, ``envelopes`` (buttons, triggers), ``relative`` (endless
encoders), ``combine`` (several sources on one target), ``spec`` (the option table), ``loader``
(TOML with file:line errors), ``binding`` (one live entry), ``engine`` (the per-frame driver),
``feedback`` and ``learn``. It knows nothing about devices beyond the control names in events.
"""
