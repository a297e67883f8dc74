"""The benchmark suite behind ``bumpkit bench`` (and ``benchmarks/`` for pytest-benchmark).

Its names are imported on first use, so that importing :mod:`bumpkit.bench.parts` (the
CLI's parser does) stays cheap.
"""

__all__ = ["Timing", "run_suite", "summarise"]


def __getattr__(name: str):
    if name in ("Timing", "summarise"):
        from bumpkit.bench import stats

        return getattr(stats, name)
    if name == "run_suite":
        from bumpkit.bench.suite import run_suite

        return run_suite
    raise AttributeError(f"module 'bumpkit.bench' has no attribute {name!r}")
