"""Bake throughput per method: the numba fast path against the numpy reference.

Each figure is :func:`bumpkit.maps.normal_from_height` with its defaults (wrap borders,
strength 51, +Y up, height alpha: a ``(H, W, 4)`` float32 map) on a random 8-bit height
map, in megapixels per second of the input, wall clock, after warm-up (the numba kernels
compiled or loaded from cache). The baseline is the same call with ``accelerated=False``,
the plain numpy implementation of the same float32 operations, measured in the same run.

The PNG figures (:func:`time_png_bake`, :func:`time_png16_read`): the 4096 x 4096
``bake normal`` to PNG, whole and its encoding, against bumpkit's earlier PNG encoder, and
the 2048 x 2048 RGBA16 read through pyspng against pypng, each in one run.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np

from bumpkit.bench.stats import summarise

__all__ = ["BAKE_METHOD_SIZES", "PNG16_READ_SIZE", "PNG_BAKE_SIZE", "smooth_height", "time_bake_methods", "time_png16_read",
           "time_png_bake"]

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


# --- PNG: the 4096 x 4096 bake to PNG and the 2048 x 2048 RGBA16 read ------------------------

#: The bake the issue names (``bumpkit bake normal`` of a 4096 x 4096 height PNG to PNG)
#: and the size of the 16-bit read.
PNG_BAKE_SIZE: tuple[int, int] = (4096, 4096)
PNG16_READ_SIZE: tuple[int, int] = (2048, 2048)


def smooth_height(width: int, height: int, seed: int = 0) -> np.ndarray:
    """A smooth 8-bit height map, cheap to make at 4096 x 4096: value noise of two octaves
    (random grids of 33 and 257 points, bilinearly interpolated, weights 1 and 1/4) and
    quantised steps, so that the normal map has both slopes and flat runs, as real ones do."""
    rng = np.random.default_rng(seed)
    total = np.zeros((height, width), np.float32)
    for points, weight in ((33, 1.0), (257, 0.25)):
        grid = rng.random((points, points)).astype(np.float32)
        rows = _bilinear_axis(grid, height, axis=0)
        total += weight * _bilinear_axis(rows, width, axis=1)
    total = np.floor(total * 6.0) / 6.0 * 0.3 + total * 0.7  # terraces
    total -= total.min()
    total /= total.max()
    return np.rint(total * 255.0).astype(np.uint8)


def _bilinear_axis(grid: np.ndarray, size: int, *, axis: int) -> np.ndarray:
    position = np.linspace(0.0, grid.shape[axis] - 1.0, size, dtype=np.float32)
    low = np.minimum(position.astype(np.int64), grid.shape[axis] - 2)
    frac = position - low
    a, b = np.take(grid, low, axis=axis), np.take(grid, low + 1, axis=axis)
    shape = [1, 1]
    shape[axis] = size
    frac = frac.reshape(shape)
    return a * (1.0 - frac) + b * frac


def time_png_bake(size: tuple[int, int] = PNG_BAKE_SIZE, *, runs: int = 3, baseline_runs: int = 1, seed: int = 0,
                  progress: Callable[[str], None] | None = None) -> dict:
    """``bumpkit bake normal`` of a ``size`` 8-bit height PNG to PNG, whole and encoding.

    The command runs in this process (``bumpkit.cli.main``, so imports and numba's cache
    are warm after the first run, which is untimed) with ``--compression fast`` and
    ``small``, and once more with bumpkit's earlier PNG encoder put in place of ``fast``
    (:data:`bumpkit.io.png_writer.EARLIER_ENCODER`: all five filters, zlib level 6, one
    thread), the baseline; runs interleaved. Encoding alone: :func:`bumpkit.io.write_png`
    of the same command's map, each setting, and Pillow's encoder (compress_level 1, its
    fastest; 8-bit only) as the compiled reference.

    Returns
    -------
    dict
        ``size``; ``whole`` and ``encode``: setting -> Timing dict (``fast``, ``small``,
        ``earlier``; ``encode`` also ``pillow-1``); ``bytes``: setting -> file size;
        ``encode_share``: setting -> encode median / whole median; ``speedup``: the
        earlier encoder's whole median / fast's, and ``encode_speedup`` the same for
        encoding alone.
    """
    import contextlib
    import io as text_io
    import tempfile
    from pathlib import Path
    from unittest import mock

    from bumpkit.cli import main
    from bumpkit.io import load_image, png_writer, write_png

    note = progress or (lambda _message: None)
    width, height = size
    with tempfile.TemporaryDirectory(prefix="bumpkit-bench-png-") as folder:
        source, out = Path(folder) / "height.png", Path(folder) / "normal.png"
        write_png(source, smooth_height(width, height, seed))

        def bake(setting: str) -> None:
            choice = "fast" if setting == "earlier" else setting
            swap = ({"fast": png_writer.EARLIER_ENCODER} if setting == "earlier" else {})
            with mock.patch.dict(png_writer.COMPRESSION, swap), contextlib.redirect_stdout(text_io.StringIO()):
                code = main(["bake", "normal", str(source), "-o", str(out), "--force", "--compression", choice])
            if code != 0:
                raise RuntimeError(f"bake normal failed with status {code}")

        note(f"bake normal {width}x{height} to PNG")
        bake("fast")  # warm-up: imports, numba's cache, the page cache
        counts = {"fast": runs, "small": baseline_runs, "earlier": baseline_runs}
        whole: dict[str, list[float]] = {name: [] for name in counts}
        for round_ in range(max(counts.values())):
            for name, count in counts.items():
                if round_ < count:
                    whole[name].append(_samples(lambda: bake(name), 1)[0])
        payload = load_image(out).pixels  # the command's own map (fast and small decode the same)
        note(f"encode {width}x{height} PNG")
        encode: dict[str, list[float]] = {name: [] for name in (*counts, "pillow-1")}
        sizes: dict[str, int] = {}
        for round_ in range(max(counts.values())):
            for name in encode:
                if round_ >= counts.get(name, runs):
                    continue
                target = Path(folder) / f"{name}.png"
                encode[name].append(_samples(lambda: _encode(target, payload, name), 1)[0])
                sizes[name] = target.stat().st_size
    whole_t = {name: summarise(values, "wall") for name, values in whole.items()}
    encode_t = {name: summarise(values, "wall") for name, values in encode.items()}
    return {
        "size": f"{width}x{height}",
        "whole": {name: t.as_dict() for name, t in whole_t.items()},
        "encode": {name: t.as_dict() for name, t in encode_t.items()},
        "bytes": sizes,
        "encode_share": {name: encode_t[name].median_ms / whole_t[name].median_ms for name in whole_t},
        "speedup": whole_t["earlier"].median_ms / whole_t["fast"].median_ms,
        "encode_speedup": encode_t["earlier"].median_ms / encode_t["fast"].median_ms,
    }


def _encode(target, pixels: np.ndarray, name: str) -> None:
    from bumpkit.io import png_writer

    if name == "pillow-1":
        from PIL import Image

        Image.fromarray(pixels).save(target, format="PNG", compress_level=1)
        return
    settings = png_writer.EARLIER_ENCODER if name == "earlier" else png_writer.COMPRESSION[name]
    with open(target, "wb") as stream:
        png_writer.encode_png(stream, pixels, 8, settings)


def time_png16_read(size: tuple[int, int] = PNG16_READ_SIZE, *, runs: int = 3, reference_runs: int = 1,
                    seed: int = 0, progress: Callable[[str], None] | None = None) -> dict:
    """:func:`bumpkit.io.load_image` of a ``size`` RGBA16 PNG (a 16-bit normal map of
    :func:`smooth_height`, the height in alpha) through pyspng, against pypng, the
    fallback (the path every such read took before), in the same run.

    Returns
    -------
    dict
        ``size``, ``bytes`` (the file), ``fast`` (Timing dict, or None where pyspng is not
        installed), ``reference`` (pypng), ``speedup`` (reference median / fast median,
        or None).
    """
    import tempfile
    from pathlib import Path
    from unittest import mock

    from bumpkit.io import load_image, png16, write_png
    from bumpkit.maps import encode_map, normal_from_height

    note = progress or (lambda _message: None)
    width, height = size
    have_fast = png16.fast_decoder() is not None
    with tempfile.TemporaryDirectory(prefix="bumpkit-bench-png16-") as folder:
        path = Path(folder) / "normal16.png"
        heights = smooth_height(width, height, seed).astype(np.float32) / np.float32(255)
        write_png(path, encode_map(normal_from_height(heights), bits=16), bits=16)
        note(f"read {width}x{height} RGBA16 PNG")
        fast = summarise(_samples(lambda: load_image(path), runs), "wall") if have_fast else None
        with mock.patch.object(png16, "fast_decoder", lambda: None):
            reference = summarise(_samples(lambda: load_image(path), reference_runs), "wall")
        size_bytes = path.stat().st_size
    return {
        "size": f"{width}x{height}",
        "bytes": size_bytes,
        "fast": fast.as_dict() if fast else None,
        "reference": reference.as_dict(),
        "speedup": reference.median_ms / fast.median_ms if fast else None,
    }
