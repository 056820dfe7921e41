"""The applications around the face: the live loop (window or offscreen), playback and recording.

Live performance, playback of a take and export differ only in their clock and their sources
(moderngl-window's pattern): one frame loop drains input events, lets state sources (mappings,
takes) write the face state, solves, draws and hands the finished frame to hooks (the recorder,
statistics, screenshots). ``frame.py`` holds that contract.
"""
