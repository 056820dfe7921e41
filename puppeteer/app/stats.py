"""Frame-time and input-latency statistics: what ``--stats`` prints and the overlay shows.

Latency is measured from an event's timestamp (``time.monotonic()`` when the input adapter
received it) to the swap of the first frame that shows it: the loop drains the queue at the
start of a frame, so every event drained for frame k is in frame k, and ``Frame.swap_time`` is
taken right after the buffer swap (offscreen: after ``glFinish``). Frame time is the interval
between consecutive swaps. Where an event's latency goes is split three ways: *queue*, from its
timestamp until the loop drains it at the start of a frame (waiting for the frame to start);
*frame*, from the drain until the frame is handed to present (mappings, solve, draw, GUI); and
*present*, the swap itself (offscreen: ``glFinish``, the rasteriser finishing the frame). Samples go into preallocated rings, so the hook allocates nothing per
frame; medians and percentiles are computed only when asked.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puppeteer.pipeline.frame import Frame


class Ring:
    """The last ``size`` float samples, without allocating per sample."""

    def __init__(self, size: int) -> None:
        # filled rather than np.zeros: zeros come from calloc, whose pages the kernel commits
        # only when first written, so a show's memory would creep up as the ring fills
        self.data = np.full(size, 0.0, dtype=np.float64)
        self.count = 0

    def add(self, value: float) -> None:
        self.data[self.count % len(self.data)] = value
        self.count += 1

    def extend(self, values: np.ndarray) -> None:
        """``add`` each of ``values`` in order, as array operations (a frame's events at once)."""
        size, n = len(self.data), len(values)
        if n > size:                   # only the newest ``size`` would survive the wrap anyway
            self.count += n - size
            values, n = values[n - size:], size
        self.data[(self.count + np.arange(n)) % size] = values
        self.count += n

    def values(self) -> np.ndarray:
        return self.data[: min(self.count, len(self.data))]

    def last(self, n: int) -> np.ndarray:
        """The newest ``n`` samples (fewer if there are not that many), oldest first."""
        n = min(n, self.count, len(self.data))
        end = self.count % len(self.data)
        if n <= end:
            return self.data[end - n:end]
        return np.concatenate([self.data[len(self.data) - (n - end):], self.data[:end]])

    def __len__(self) -> int:
        return min(self.count, len(self.data))


@dataclass(frozen=True)
class Summary:
    frames: int
    seconds: float
    fps: float
    frame_median_ms: float
    frame_p99_ms: float
    latency_events: int
    latency_median_ms: float
    latency_p99_ms: float
    phases_ms: dict[str, float]
    queue_median_ms: float = 0.0       # event timestamp -> drained at the frame's start
    queue_p99_ms: float = 0.0
    frame_work_median_ms: float = 0.0  # drained -> handed to present, per frame
    present_median_ms: float = 0.0     # the swap (or glFinish) itself, per frame
    scale: float = 1.0                 # the render scale of the last frame (the caller knows it)

    def as_dict(self) -> dict:
        """The summary as plain numbers (``--stats --json``), the same keys on every machine."""
        return {
            "frames": self.frames, "seconds": round(self.seconds, 4), "fps": round(self.fps, 2),
            "frame_ms": {"median": round(self.frame_median_ms, 3), "p99": round(self.frame_p99_ms, 3)},
            "latency_ms": {"events": self.latency_events, "median": round(self.latency_median_ms, 3),
                           "p99": round(self.latency_p99_ms, 3)},
            "latency_parts_ms": {"queue_median": round(self.queue_median_ms, 3),
                                 "queue_p99": round(self.queue_p99_ms, 3),
                                 "frame_median": round(self.frame_work_median_ms, 3),
                                 "present_median": round(self.present_median_ms, 3)},
            "phases_ms": {k: round(v, 3) for k, v in self.phases_ms.items()},
            "scale": self.scale,
        }

    def lines(self) -> list[str]:
        out = [f"frames {self.frames} in {self.seconds:.2f} s: {self.fps:.1f} fps; frame time "
               f"median {self.frame_median_ms:.2f} ms, p99 {self.frame_p99_ms:.2f} ms"]
        if self.latency_events:
            out.append(f"event-to-swap latency over {self.latency_events} events: median "
                       f"{self.latency_median_ms:.2f} ms, p99 {self.latency_p99_ms:.2f} ms")
        else:
            out.append("event-to-swap latency: no input events")
        if self.latency_events:
            out.append(f"where an event waits: queue (until its frame starts) median {self.queue_median_ms:.2f} ms, "
                       f"p99 {self.queue_p99_ms:.2f} ms; frame (drain to present) {self.frame_work_median_ms:.2f} ms; "
                       f"present {self.present_median_ms:.2f} ms")
        if self.phases_ms:
            out.append("median per frame: " + ", ".join(f"{k} {v:.2f} ms" for k, v in self.phases_ms.items()))
        return out


class LatencyStats:
    """A FrameHook that records frame intervals, event latencies and per-phase times."""

    def __init__(self, frames: int = 1 << 16, events: int = 1 << 20, warmup: int = 0) -> None:
        self.frame_times = Ring(frames)
        self.latencies = Ring(events)
        self.queue_waits = Ring(events)
        self.frame_work = Ring(frames)
        self.presents = Ring(frames)
        self.phases: dict[str, Ring] = {}
        self.warmup = warmup
        self._frames = frames
        self._last_swap: float | None = None
        self._first_swap: float | None = None
        self.frames = 0

    def on_frame(self, frame: Frame) -> None:
        swap = frame.swap_time
        if swap is None:
            return
        self.frames += 1
        if self.frames <= self.warmup:
            self._last_swap = swap
            return
        if self._first_swap is None:
            self._first_swap = self._last_swap if self._last_swap is not None else swap
        if self._last_swap is not None:
            self.frame_times.add(swap - self._last_swap)
        self._last_swap = swap
        events = frame.events
        stamps = np.fromiter((ev.timestamp for ev in events), np.float64, len(events))
        self.latencies.extend(swap - stamps)
        drained, presenting = frame.drain_time, frame.present_time
        if drained is not None and presenting is not None:
            self.queue_waits.extend(drained - stamps)
            self.frame_work.add(presenting - drained)
            self.presents.add(swap - presenting)

    def add_phase(self, name: str, seconds: float) -> None:
        ring = self.phases.get(name)
        if ring is None:
            ring = self.phases[name] = Ring(self._frames)
        ring.add(seconds)

    def recent_frame_ms(self, n: int = 60) -> float:
        """Mean frame time of the last ``n`` frames (for the overlay), 0 before two frames."""
        recent = self.frame_times.last(n)
        return float(recent.mean() * 1000.0) if len(recent) else 0.0

    def recent_latency_ms(self, n: int = 500) -> float | None:
        """Median event-to-swap latency of the last ``n`` events (overlay), None without any."""
        recent = self.latencies.last(n)
        return float(np.median(recent) * 1000.0) if len(recent) else None

    def summary(self) -> Summary:
        ft = self.frame_times.values()
        lat = self.latencies.values()
        seconds = (self._last_swap - self._first_swap) if self._first_swap is not None and self._last_swap is not None else 0.0
        counted = len(ft)

        def pct(a: np.ndarray, q: float) -> float:
            return float(np.percentile(a, q) * 1000.0) if len(a) else 0.0

        return Summary(
            frames=self.frames, seconds=seconds, fps=counted / seconds if seconds > 0 else 0.0,
            frame_median_ms=pct(ft, 50), frame_p99_ms=pct(ft, 99),
            latency_events=len(lat), latency_median_ms=pct(lat, 50), latency_p99_ms=pct(lat, 99),
            phases_ms={k: pct(r.values(), 50) for k, r in self.phases.items() if len(r)},
            queue_median_ms=pct(self.queue_waits.values(), 50), queue_p99_ms=pct(self.queue_waits.values(), 99),
            frame_work_median_ms=pct(self.frame_work.values(), 50),
            present_median_ms=pct(self.presents.values(), 50))

    def close(self) -> None:
        pass
