"""Summaries of repeated timings."""

from __future__ import annotations

import statistics
from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class Timing:
    """Median, min and max of ``count`` samples, in milliseconds, and the clock used."""

    median_ms: float
    min_ms: float
    max_ms: float
    count: int
    clock: str

    def as_dict(self) -> dict:
        return asdict(self)


def summarise(samples_s: list[float], clock: str) -> Timing:
    ms = [s * 1000.0 for s in samples_s]
    return Timing(statistics.median(ms), min(ms), max(ms), len(ms), clock)
