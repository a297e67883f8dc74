"""The benchmark suite behind ``bumpkit bench`` (and ``benchmarks/`` for pytest-benchmark)."""

from bumpkit.bench.stats import Timing, summarise
from bumpkit.bench.suite import run_suite

__all__ = ["Timing", "run_suite", "summarise"]
