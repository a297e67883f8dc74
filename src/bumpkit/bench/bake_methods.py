"""Bake throughput per method: the numba fast path against the numpy reference.

Each figure is :func:`bumpkit.maps.normal_from_height` with its defaults (wrap borders,
strength 51, +Y up, height alpha: a ``(H, W, 4)`` float32 map) on a random 8-bit height
map, in megapixels per second of the input, wall clock, after warm-up (the numba kernels
compiled or loaded from cache). The baseline is the same call with ``accelerated=False``,
the plain numpy implementation of the same float32 operations, measured in the same run.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np

from bumpkit.bench.stats import summarise

__all__ = ["BAKE_METHOD_SIZES", "time_bake_methods"]

#: Sizes measured by default: the ggsample09 map and the issue's 4096 x 4096 target.
BAKE_METHOD_SIZES: tuple[tuple[int, int], ...] = ((1024, 512), (4096, 4096))


def _samples(fn: Callable[[], object], runs: int) -> list[float]:
    out = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        out.append(time.perf_counter() - start)
    return out


def time_bake_methods(
    sizes: Sequence[tuple[int, int]] = BAKE_METHOD_SIZES,
    methods: Sequence[str] | None = None,
    *,
    runs: int = 5,
    reference_runs: int = 1,
    seed: int = 0,
    progress: Callable[[str], None] | None = None,
) -> list[dict]:
    """Time every method at every size; one JSON-ready row per (method, size).

    Parameters
    ----------
    sizes
        ``(width, height)`` pairs.
    methods
        Kernel names (default: all of :data:`bumpkit.maps.METHODS`).
    runs, reference_runs
        Timed repetitions of the fast path and of the numpy reference (the reference
        takes seconds at 4096 x 4096, so one run is the default); one untimed warm-up
        run of the fast path precedes them.
    seed
        Seed of the random height map.
    progress
        Called with a short description before each measurement.

    Returns
    -------
    list of dict
        Keys: ``method``, ``size`` (``"WxH"``), ``megapixels``, ``accelerated`` (numba
        used), ``fast`` and ``reference`` (:class:`~bumpkit.bench.stats.Timing` as
        dicts, wall clock), ``fast_mpx_s``, ``reference_mpx_s`` and ``speedup``
        (reference time / fast time).
    """
    from bumpkit.maps import METHODS, normal_from_height
    from bumpkit.maps.gradients import accelerated_available, warm_up

    note = progress or (lambda _message: None)
    warm_up()
    rows = []
    rng = np.random.default_rng(seed)
    for width, height in sizes:
        heights = rng.integers(0, 256, (height, width), dtype=np.uint8)
        megapixels = width * height / 1e6
        for method in methods or METHODS:
            note(f"bake {method} {width}x{height}")
            normal_from_height(heights, method=method)  # warm-up: first touch of the output pages
            fast = summarise(_samples(lambda: normal_from_height(heights, method=method), runs), "wall")
            reference = summarise(
                _samples(lambda: normal_from_height(heights, method=method, accelerated=False), reference_runs),
                "wall",
            )
            rows.append({
                "method": method,
                "size": f"{width}x{height}",
                "megapixels": megapixels,
                "accelerated": accelerated_available(),
                "fast": fast.as_dict(),
                "reference": reference.as_dict(),
                "fast_mpx_s": megapixels / (fast.median_ms / 1000.0),
                "reference_mpx_s": megapixels / (reference.median_ms / 1000.0),
                "speedup": reference.median_ms / fast.median_ms,
            })
    return rows
