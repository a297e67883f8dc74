r"""Float maps to and from 8- or 16-bit unsigned samples, the form PNG files store.

Signed channels (normal components, offsets scaled into [-1, 1]) are biased,
:math:`c = \operatorname{round}((0.5\,v + 0.5) \cdot T)`; unsigned channels (height,
alpha, Toksvig length) are stored as :math:`c = \operatorname{round}(v \cdot T)`, with
:math:`T = 2^{\text{bits}} - 1`, rounding half to even, clipped to :math:`0 \ldots T`.
For 8 bits and 3 signed channels of 4 this is :func:`bumpkit.maps.encode_unorm8`
exactly (the same float32 steps). Large maps are encoded a band of rows at a time (bands
in threads, up to four), so the only full-size allocation is the output.
"""

from __future__ import annotations

import os
import queue
from concurrent.futures import ThreadPoolExecutor

import numpy as np

__all__ = ["decode_map", "encode_map", "set_workers", "workers"]

_BAND_TEXELS = 1 << 20
_WORKERS = max(1, min(4, os.cpu_count() or 1))  # the default; set_workers changes it


def workers() -> int:
    """Most bands :func:`encode_map` converts at once (threads)."""
    return _WORKERS


def set_workers(count: int) -> None:
    """At most ``count`` (>= 1) bands at once, e.g. one per thread a bake worker may use."""
    global _WORKERS
    _WORKERS = max(1, int(count))
_HALF = np.float32(0.5)
_ONE = np.float32(1.0)
_TWO = np.float32(2.0)


def _full_scale(bits: int) -> tuple[np.float32, type]:
    if bits == 8:
        return np.float32(255.0), np.uint8
    if bits == 16:
        return np.float32(65535.0), np.uint16
    raise ValueError(f"bits must be 8 or 16, got {bits!r}")


def encode_map(values: np.ndarray, *, bits: int = 8, signed: int = 3) -> np.ndarray:
    r"""Encode a float map as unsigned integer samples.

    Parameters
    ----------
    values : (H, W) or (H, W, C) ndarray of float
        The map; the first ``signed`` channels in [-1, 1], the rest in [0, 1].
    bits : {8, 16}, keyword-only
    signed : int, keyword-only
        How many leading channels are signed (biased by :math:`0.5 v + 0.5`).

    Returns
    -------
    ndarray of uint8 or uint16, the shape of ``values``

    Raises
    ------
    ValueError
        Not a float array, non-finite values, a bad ``bits`` or ``signed``.
    """
    top, dtype = _full_scale(bits)
    values = np.asarray(values)
    if values.dtype.kind != "f":
        raise ValueError(f"expected a float map, got dtype {values.dtype}")
    shaped = values if values.ndim == 3 else values[..., np.newaxis]
    if shaped.ndim != 3 or not 0 <= signed <= shaped.shape[2]:
        raise ValueError(f"cannot encode shape {values.shape} with {signed} signed channels")
    channels = shaped.shape[2]
    # per-channel factors keep every step a contiguous in-place pass; for an unsigned
    # channel v * 1 + 0 is v, so the float32 steps stay those of (0.5 v + 0.5) T
    scale = np.where(np.arange(channels) < signed, _HALF, _ONE).astype(np.float32)
    offset = np.where(np.arange(channels) < signed, _HALF, np.float32(0.0)).astype(np.float32)
    out = np.empty(shaped.shape, dtype=dtype)
    rows = max(1, _BAND_TEXELS // max(1, shaped.shape[1]))
    starts = range(0, shaped.shape[0], rows)
    workers = min(len(starts), _WORKERS)
    buffers = queue.SimpleQueue()  # one float32 band per worker, reused
    for _ in range(workers):
        buffers.put(np.empty((min(rows, shaped.shape[0]),) + shaped.shape[1:], dtype=np.float32))

    def encode_band(start: int) -> None:
        source = shaped[start : start + rows]
        if source.size and not (np.isfinite(source.min()) and np.isfinite(source.max())):
            raise ValueError("map contains non-finite values (NaN or infinity)")  # min/max carry NaN
        buffer = buffers.get()
        band = buffer[: source.shape[0]]
        band[...] = source
        band *= scale
        band += offset
        band *= top
        np.rint(band, out=band)
        if band.size and (band.min() < 0.0 or band.max() > top):
            np.clip(band, 0.0, top, out=band)
        out[start : start + rows] = band
        buffers.put(buffer)

    if workers <= 1:
        for start in starts:
            encode_band(start)
    else:  # numpy's passes over a band release the GIL: bands go to threads
        with ThreadPoolExecutor(max_workers=workers) as pool:
            for done in [pool.submit(encode_band, start) for start in starts]:
                done.result()
    return out if values.ndim == 3 else out[..., 0]


def decode_map(samples: np.ndarray, *, signed: int = 3) -> np.ndarray:
    r"""Decode unsigned samples into a float32 map (the inverse of :func:`encode_map`).

    :math:`v = 2c/T - 1` for the first ``signed`` channels, :math:`v = c/T` for the rest,
    with :math:`T` from the dtype (uint8: 255, uint16: 65535). Vectors are not
    renormalised. The round trip is within :math:`1/T` for signed channels and
    :math:`0.5/T` for unsigned ones.
    """
    samples = np.asarray(samples)
    if samples.dtype == np.uint8:
        top = np.float32(255.0)
    elif samples.dtype == np.uint16:
        top = np.float32(65535.0)
    else:
        raise ValueError(f"expected uint8 or uint16 samples, got dtype {samples.dtype}")
    out = samples.astype(np.float32)
    out /= top
    shaped = out if out.ndim == 3 else out[..., np.newaxis]
    if not 0 <= signed <= shaped.shape[-1]:
        raise ValueError(f"cannot decode shape {samples.shape} with {signed} signed channels")
    biased = shaped[..., :signed]
    biased *= _TWO
    biased -= _ONE
    return out
