"""The applications around the face: the live loop (window or offscreen), playback and recording.

Live performance, playback of a take and export differ only in their clock, surface, sources and
hooks (moderngl-window's pattern): the one frame loop (``puppeteer.pipeline.loop``) drains input
events, lets state sources (mappings, takes) write the face state, poses and draws it through the
frame composer and hands the finished frame to hooks (the recorder, statistics, screenshots).
``playback.py`` is ``puppeteer play``: this app with a take and no devices.
"""
