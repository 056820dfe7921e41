"""Line-based slider protocols: deej's ``v1|v2|...|vN`` and plain comma/space separated numbers.

Both are packetizers in the sense of pyserial's ``serial.threaded``: pure classes, no port, fed
with whatever bytes arrived and returning complete frames, so they are tested without hardware.
A frame is a list of values normalised to 0..1, one per channel.

Why the strictness: a slider box on a USB serial line sends partial lines when the port is
opened mid-line, line noise when a cable is wiggled, and anything at all when the wrong baud
rate is set. Every line that is not exactly right (not text, too long, wrong number of fields,
not a number, NaN or infinity, outside the range) is dropped and counted in ``bad`` by reason;
nothing raises, and the caller keeps the last good frame. The first line after ``reset`` is
dropped as ``partial_line`` because the port may have been opened in its middle.
"""

from __future__ import annotations

import math

from puppeteer.inputs.serial.packetizer import Packetizer

MAX_LINE = 256  # bytes; a longer "line" is garbage (or the wrong baud rate)


class LinePacketizer(Packetizer):
    """Split bytes into lines and lines into frames; subclasses implement ``parse``."""

    def __init__(self, channels: int | None = None, max_line: int = MAX_LINE) -> None:
        self.max_line = max_line
        super().__init__(channels)

    def reset(self) -> None:
        super().reset()
        self._skip_first = True      # the port may have been opened mid-line
        self._discarding = False

    def feed(self, data: bytes) -> list[list[float]]:
        out: list[list[float]] = []
        self._buffer += data
        while True:
            end = self._buffer.find(b"\n")
            if end < 0:
                if len(self._buffer) > self.max_line:
                    self.bad["overlong_line"] += 1
                    self._buffer.clear()
                    self._discarding = True  # the rest of this line is garbage too
                break
            line = bytes(self._buffer[:end])
            del self._buffer[:end + 1]
            if self._discarding:
                self._discarding = False
                continue
            if self._skip_first:
                self._skip_first = False
                self.bad["partial_line"] += 1
                continue
            frame = self._frame(line)
            if frame is not None:
                self.frames += 1
                out.append(frame)
        return out

    def _frame(self, line: bytes) -> list[float] | None:
        if len(line) > self.max_line:
            self.bad["overlong_line"] += 1
            return None
        try:
            text = line.decode("ascii").strip()
        except UnicodeDecodeError:
            self.bad["not_text"] += 1
            return None
        if not text:
            return None  # blank lines (e.g. a lone \r) are harmless
        values = self.parse(text)
        if values is None:
            return None
        return values if self.settled(len(values)) else None

    def parse(self, text: str) -> list[float] | None:
        raise NotImplementedError


class DeejLines(LinePacketizer):
    """deej's protocol: ``v1|v2|...|vN`` newline, integers 0..1023 (github.com/omriharel/deej)."""

    name = "deej"
    maximum = 1023

    def parse(self, text: str) -> list[float] | None:
        fields = text.split("|")
        try:
            values = [int(f) for f in fields]
        except ValueError:
            self.bad["not_a_number"] += 1
            return None
        if any(not 0 <= v <= self.maximum for v in values):
            self.bad["out_of_range"] += 1
            return None
        return [v / self.maximum for v in values]


class NumberLines(LinePacketizer):
    """Comma- or space-separated numbers in a configured range, e.g. ``512, 0, 1023``."""

    name = "numbers"

    def __init__(self, low: float = 0.0, high: float = 1023.0, channels: int | None = None,
                 max_line: int = MAX_LINE) -> None:
        if not (math.isfinite(low) and math.isfinite(high)) or low == high:
            raise ValueError(f"bad number range {low}..{high}")
        self.low, self.high = float(low), float(high)
        super().__init__(channels, max_line)

    def parse(self, text: str) -> list[float] | None:
        fields = text.replace(",", " ").replace(";", " ").split()
        try:
            values = [float(f) for f in fields]
        except ValueError:
            self.bad["not_a_number"] += 1
            return None
        if not all(math.isfinite(v) for v in values):
            self.bad["not_finite"] += 1
            return None
        lo, hi = min(self.low, self.high), max(self.low, self.high)
        if any(not lo <= v <= hi for v in values):
            self.bad["out_of_range"] += 1
            return None
        return [(v - self.low) / (self.high - self.low) for v in values]
