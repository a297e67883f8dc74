"""Frame rate and per-frame GPU time for the panel.

The GPU time is an OpenGL timer query (``GL_TIME_ELAPSED``) around the scene draws of a
frame: the Renderer's passes, not the panel or the copy to the window. On a software
rasteriser (Mesa llvmpipe) the "GPU" is the CPU's threads and the query times the
driver's command queue rather than the rasterisation, so the number is not reliable there;
the panel says so.
"""

from __future__ import annotations

from collections import deque
from contextlib import contextmanager

import numpy as np

HISTORY = 120
"""Frames kept for the plots and the averages (2 s at 60 fps)."""
RECENT = 30


class FrameStats:
    def __init__(self, ctx, *, history: int = HISTORY):
        self._query = ctx.query(time=True)
        self.frame_seconds: deque[float] = deque(maxlen=history)
        self.gpu_ms: deque[float] = deque(maxlen=history)

    def tick(self, seconds: float) -> None:
        """Record the wall time of the frame that just ended."""
        if seconds > 0.0:
            self.frame_seconds.append(float(seconds))

    @contextmanager
    def gpu_timer(self):
        """Time the GL work inside the block. Reading the result waits for the GPU, which
        costs nothing here: the Renderer has already read its frame back."""
        with self._query:
            yield
        self.gpu_ms.append(self._query.elapsed / 1e6)

    @property
    def fps(self) -> float:
        """Frames per second over the history: ``n / Σ Δt``."""
        total = sum(self.frame_seconds)
        return len(self.frame_seconds) / total if total > 0.0 else 0.0

    @property
    def frame_ms(self) -> float:
        return 1000.0 / self.fps if self.fps > 0.0 else 0.0

    @property
    def gpu_ms_now(self) -> float:
        """The median of the last :data:`RECENT` frames: a shader compile (a first frame, a
        reload) inside the timed block would swamp a mean."""
        recent = list(self.gpu_ms)[-RECENT:]
        return float(np.median(recent)) if recent else 0.0

    def frame_ms_history(self) -> np.ndarray:
        return np.asarray(self.frame_seconds, dtype=np.float32) * 1000.0
