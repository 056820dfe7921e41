"""Render a take once into every requested output (video, PNG sequence), with progress and timing.

One render pass feeds all writers, so ``--video`` and ``--frames`` together cost one render
(``TakeRenderer.frames``: the next frame is solved while llvmpipe draws this one, pixels are read
into reused buffers, x264 encodes in FFmpeg's own process). The result says how long it took and the speed as a multiple of real time (what the benchmark and
the command print).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from puppeteer.takes.render import TakeRenderer, frame_count
from puppeteer.takes.take import Take
from puppeteer.takes.video import PngWriter, Progress, VideoWriter, check_size
from puppeteer.timecode.smpte import RATES, Rate, from_seconds


@dataclass
class ExportResult:
    frames: int
    seconds: float          # wall time of the render and encode
    video_seconds: float    # length of what was rendered

    @property
    def speed(self) -> float:
        """Multiple of real time (2.0: a 10 s take took 5 s)."""
        return self.video_seconds / self.seconds if self.seconds > 0 else float("inf")


def export_timecode(take: Take, start: float = 0.0, fps: float = 30.0):
    """The SMPTE timecode of an export's first frame (the take's start timecode plus ``start``),
    counted at the video's own rate (a container's timecode track runs at its frame rate), None
    for a take without one or a rate that has no timecode (not a whole number, nor 29.97)."""
    tc = take.timecode
    if tc is None:
        return None
    if abs(fps - 30000 / 1001) < 1e-3:
        rate = RATES["29.97df"]
    elif abs(fps - round(fps)) < 1e-6:
        rate = RATES.get(str(round(fps))) or Rate(str(round(fps)), round(fps), float(round(fps)), False, 3)
    else:
        return None
    return from_seconds(tc.time + start + 1e-4, rate)


def export_take(take: Take, video: Path | None = None, frames: Path | None = None, fps: float = 30.0,
                size: tuple[int, int] = (1280, 720), samples: int | None = None, preset: str = "ultrafast",
                view: str = "front", start: float = 0.0, end: float | None = None, progress: bool = True,
                stream=None, rig=None, aa: str | None = None, backdrop=None) -> ExportResult:
    """Render ``take`` at ``fps`` from ``start`` to ``end`` into an MP4 and/or a PNG folder.

    The frames are the frame loop's on a fixed clock (``TakeRenderer.frames``): the next frame is
    solved while the GPU threads draw this one, and frames are read into reused buffers. ``rig``:
    a FaceRig to draw instead of the default head (``--face RIGDIR``). ``aa``: antialiasing mode
    (``render/antialias.py``; default ``fxaa``), or ``samples`` for an MSAA mode by its count.
    ``backdrop``: what is behind the face (``render/background.py``); a transparent one writes
    RGBA PNGs and a video with alpha (``.mov``: ProRes 4444, ``.webm``: VP9).
    """
    if video is not None:
        check_size(size)
    end = take.duration if end is None else min(end, take.duration)
    total = frame_count(max(0.0, end - start), fps)
    with TakeRenderer(size, view, samples, rig=rig, aa=aa, backdrop=backdrop) as renderer:
        writers: list[VideoWriter | PngWriter] = []
        alpha = renderer.components == 4
        try:
            if video is not None:
                writers.append(VideoWriter(video, renderer.size, fps, preset=preset, alpha=alpha,
                                           timecode=export_timecode(take, start, fps)))
            if frames is not None:
                writers.append(PngWriter(frames, renderer.size, alpha=alpha))
            bar = Progress(total, fps, stream=stream) if progress else None
            began = time.perf_counter()
            done = 0
            # the video writer holds a frame until its feeder has piped it: reuse buffers only after that
            buffers = VideoWriter.queue_frames + 3
            for i, _, raw in renderer.frames(take, fps, start, end, raw=True, buffers=buffers):
                for w in writers:
                    w.write(raw)
                done = i + 1
                if bar is not None:
                    bar.update(done)
            for w in writers:
                w.close()
            writers.clear()
            seconds = time.perf_counter() - began
        finally:
            for w in writers:  # an error midway: stop the encoder, keep the message of the first error
                try:
                    w.close()
                except Exception:  # noqa: BLE001 - closing after an error: the first error is the one to report
                    pass
    return ExportResult(done, seconds, done / fps)
