"""Frames out: H.264 video (or video with alpha) through imageio-ffmpeg, PNG sequences, a progress bar.

imageio-ffmpeg is a maintained binding that ships its own static FFmpeg binary in the wheel (no
system FFmpeg needed); frames go to it as raw RGB over a pipe, so x264 encodes in its own
process, on the other core, while the next frame renders. A feeder thread holds up to
``queue_frames`` frames so a pipe write never stalls the renderer. Frames arrive bottom row
first, as GL reads them, and FFmpeg's ``vflip`` turns them (cheaper than a copy per frame here).

Frames over a transparent backdrop carry alpha: RGBA, premultiplied as drawn. They become straight
alpha (what PNG and the codecs store) on the feeder thread, and go to a codec that keeps alpha:
ProRes 4444 in ``.mov`` (what Resolve, Premiere and Final Cut take) or VP9 in ``.webm`` (what OBS,
browsers and three.js video textures take). H.264 has no alpha, so ``.mp4``/``.mkv`` refuse it.
"""

from __future__ import annotations

import io
import queue
import sys
import threading
import time
from pathlib import Path

import numpy as np
from PIL import Image

from puppeteer.errors import UserError
from puppeteer.outputs import write_bytes_replacing
from puppeteer.render.background import straight_alpha

PRESETS = ("ultrafast", "superfast", "veryfast", "faster", "fast", "medium")
VIDEO_SUFFIXES = (".mp4", ".mkv", ".mov", ".webm")
ALPHA_SUFFIXES = (".mov", ".webm")


def codec_for(path: Path, alpha: bool, crf: int, preset: str) -> tuple[str, str, list[str]]:
    """(codec, output pixel format, FFmpeg options) for a video at ``path``; UserError for a
    container that cannot hold what is asked."""
    suffix = path.suffix.lower()
    if suffix not in VIDEO_SUFFIXES:
        raise UserError(f"--video {str(path)!r} must name a {', '.join(VIDEO_SUFFIXES)} file")
    if alpha and suffix not in ALPHA_SUFFIXES:
        raise UserError(f"--video {str(path)!r}: H.264 has no alpha; with --background transparent write a .mov "
                        "(ProRes 4444) or a .webm (VP9)")
    if suffix == ".webm":
        return "libvpx-vp9", "yuva420p" if alpha else "yuv420p", [
            "-b:v", "0", "-crf", str(min(63, crf + 12)), "-deadline", "realtime", "-cpu-used", "8",
            "-row-mt", "1", "-vf", "vflip"]
    if alpha:
        return "prores_ks", "yuva444p10le", ["-profile:v", "4444", "-vendor", "apl0", "-vf", "vflip"]
    return "libx264", "yuv420p", ["-crf", str(crf), "-preset", preset, "-vf", "vflip", "-movflags", "+faststart"]


def check_size(size: tuple[int, int]) -> tuple[int, int]:
    """H.264 in yuv420p needs even sides."""
    if size[0] % 2 or size[1] % 2:
        raise UserError(f"video size {size[0]}x{size[1]} must have even sides for H.264, e.g. "
                        f"{size[0] + size[0] % 2}x{size[1] + size[1] % 2}")
    return size


def check_writable(path: Path) -> None:
    try:
        with open(path, "wb"):
            pass
    except OSError as exc:
        raise UserError(f"cannot write {path}: {exc.strerror or exc}") from None


class VideoWriter:
    """Encodes bottom-up RGB frames of ``size`` to H.264 at ``fps`` (``alpha``: premultiplied
    RGBA frames to ProRes 4444 .mov or VP9 .webm with alpha; see ``codec_for``; ``straight``:
    the RGBA frames already have straight alpha, as PNG files do); ``timecode``: the first
    frame's SMPTE timecode, written as the file's ``timecode`` metadata."""

    queue_frames = 3

    def __init__(self, path: Path | str, size: tuple[int, int], fps: float, crf: int = 20,
                 preset: str = "ultrafast", alpha: bool = False, timecode=None, straight: bool = False) -> None:
        import imageio_ffmpeg  # noqa: PLC0415 - the FFmpeg wrapper only when a video is written
        if preset not in PRESETS:
            raise UserError(f"unknown x264 preset {preset!r}; valid: {', '.join(PRESETS)}")
        self.path = Path(path)
        self.size = check_size(size)
        self.alpha = alpha
        self.premultiplied = alpha and not straight
        codec, pix_fmt, params = codec_for(self.path, alpha, crf, preset)
        if timecode is not None:       # the first frame's SMPTE timecode, as editors and players read it
            params = params + ["-timecode", str(timecode)]
        check_writable(self.path)
        self._gen = imageio_ffmpeg.write_frames(
            str(self.path), self.size, fps=fps, codec=codec, quality=None, macro_block_size=2,
            pix_fmt_in="rgba" if alpha else "rgb24", pix_fmt_out=pix_fmt,
            ffmpeg_log_level="error", output_params=params)
        self._gen.send(None)
        self._queue: queue.Queue = queue.Queue(self.queue_frames)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._feed, name="video-feeder", daemon=True)
        self._thread.start()
        self.frames = 0

    def _feed(self) -> None:
        while (data := self._queue.get()) is not None:
            if self._error is None:
                try:
                    if self.premultiplied:
                        data = straight_alpha(np.frombuffer(data, np.uint8).reshape(-1, 4)).tobytes()
                    self._gen.send(data)
                except (OSError, RuntimeError, StopIteration) as exc:  # FFmpeg died (disk full ...)
                    self._error = exc

    def write(self, raw: bytes | np.ndarray) -> None:
        if self._error is not None:
            self._fail()
        self._queue.put(raw)
        self.frames += 1

    def _fail(self) -> None:
        first = str(self._error).strip().splitlines()[-1] if str(self._error).strip() else type(self._error).__name__
        raise UserError(f"writing {self.path} failed: {first}")

    def close(self) -> None:
        self._queue.put(None)
        self._thread.join()
        try:
            self._gen.close()
        except (OSError, RuntimeError) as exc:
            self._error = self._error or exc
        if self._error is not None:
            self._fail()


class PngWriter:
    """Writes frames as DIR/frame_00000.png ... (bottom-up RGB in, upright images out; with
    ``alpha``, premultiplied RGBA in, straight-alpha RGBA PNGs out)."""

    def __init__(self, folder: Path | str, size: tuple[int, int], alpha: bool = False) -> None:
        self.folder = Path(folder)
        self.size = size
        self.alpha = alpha
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"cannot create {self.folder}: {exc.strerror or exc}") from None
        self.frames = 0

    def write(self, raw: bytes | np.ndarray) -> None:
        components = 4 if self.alpha else 3
        pixels = np.frombuffer(raw, np.uint8).reshape(self.size[1], self.size[0], components)[::-1]
        path = self.folder / f"frame_{self.frames:05d}.png"
        png = io.BytesIO()
        if self.alpha:
            Image.fromarray(straight_alpha(pixels), "RGBA").save(png, "PNG", compress_level=1)
        else:
            Image.fromarray(pixels, "RGB").save(png, "PNG", compress_level=1)
        write_bytes_replacing(path, png.getvalue())   # a temp file and a rename: a link there is replaced
        self.frames += 1

    def close(self) -> None:
        pass


class Progress:
    """A one-line progress bar on stderr (a line per tenth when stderr is not a terminal)."""

    def __init__(self, total: int, fps: float, label: str = "export", stream=None, width: int = 30) -> None:
        self.total, self.fps, self.label = max(1, total), fps, label
        self.stream = stream or sys.stderr
        self.width = width
        self.start = time.perf_counter()
        self._tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self._shown = -1
        self._last = 0.0

    def speed(self, done: int) -> float:
        """Export speed as a multiple of real time (video seconds per wall second)."""
        elapsed = time.perf_counter() - self.start
        return (done / self.fps) / elapsed if elapsed > 0 else 0.0

    def update(self, done: int) -> None:
        now = time.perf_counter()
        tenth = done * 10 // self.total
        if self._tty and (now - self._last < 0.1 and done < self.total):
            return
        if not self._tty and tenth == self._shown:
            return
        self._last, self._shown = now, tenth
        filled = self.width * done // self.total
        bar = "#" * filled + "." * (self.width - filled)
        text = f"{self.label} [{bar}] {100 * done // self.total:3d}% {done}/{self.total} frames, {self.speed(done):.2f}x real time"
        self.stream.write(("\r" + text) if self._tty else text + "\n")
        if self._tty and done >= self.total:
            self.stream.write("\n")
        self.stream.flush()
