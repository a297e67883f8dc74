"""Frame against frame in numbers and pictures (numpy only), for ``homework check``.

Frames are (H, W, 4) uint8 and compared on RGB (the original's window shows no alpha):

* PSNR = 10 log10(255² / MSE) over all pixels and the three channels (inf if equal;
  :func:`bumpkit.analysis.metrics.psnr_from_mse`);
* the maximum error, in 1/255 steps;
* the share of *differing* pixels: some channel off by more than
  :attr:`Thresholds.pixel_tolerance` steps.

A frame matches its reference when its PSNR is at least :attr:`Thresholds.min_psnr` and
its differing share at most :attr:`Thresholds.max_differing_share`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpkit.analysis.metrics import psnr_from_mse


@dataclass(frozen=True)
class Thresholds:
    """When a student's frame counts as the reference's (kept as data, as in Filament).

    Measured on llvmpipe at 640x480 (and 160x120): answers written another way (``2.0 *
    t - 1.0``, ``t - 0.5``, ``.rgb``) give identical frames; the nearest mistake, a
    decoded normal left unnormalised, is off by more than 2/255 on 0.3 to 0.8% of the
    pixels (PSNR about 50 dB), a flat normal on 9 to 16% (PSNR about 32 dB).

    ``max_time_ratio`` bounds the student's frame time over the answer's
    (:mod:`bumpkit.homework.speed`). Measured on llvmpipe at 64x48 to 640x480: the answer
    and answers written another way take 0.7 to 1.2 times the answer's time; the loop
    ``while (k > 0.0) { k = k * 0.5 + tc.x; }``, which never ends on a GPU, 140 to 400
    times (llvmpipe cuts it after 65535 rounds). 8 leaves a student's honest detour
    (a few texture reads more) far inside, and such a loop far outside.
    """

    pixel_tolerance: int = 2
    max_differing_share: float = 0.001
    min_psnr: float = 40.0
    max_time_ratio: float = 8.0

    def describe(self) -> str:
        """The thresholds in a clause, in the current language."""
        from bumpkit.i18n import tr

        return tr("PSNR >= {psnr} dB and at most {share} of the pixels off by more than {tolerance}/255",
                  psnr=f"{self.min_psnr:g}", share=f"{self.max_differing_share:.1%}", tolerance=self.pixel_tolerance)


@dataclass(frozen=True)
class FrameComparison:
    """How far one frame is from another (see the module notes)."""

    phase: float
    psnr: float
    max_error: int
    differing_share: float

    def passes(self, thresholds: Thresholds) -> bool:
        return self.psnr >= thresholds.min_psnr and self.differing_share <= thresholds.max_differing_share


def max_channel_error(frame: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """(H, W) int: the largest RGB difference of each pixel, in 1/255 steps."""
    return _largest(_rgb_abs_difference(frame, reference))


def _rgb_abs_difference(frame: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """(H, W, C) int16: ``|frame - reference|`` with the alpha channel's (C = 4) set to 0.

    Whole contiguous pixels are subtracted and alpha zeroed afterwards: several times
    faster than subtracting the strided RGB views (``--watch`` compares a dozen frames a
    round)."""
    if frame.shape != reference.shape:
        raise ValueError(f"frames differ in shape: {frame.shape} and {reference.shape}")
    diff = np.subtract(frame, reference, dtype=np.int16)
    diff[..., 3:] = 0
    return np.abs(diff, out=diff)


def _largest(values: np.ndarray) -> np.ndarray:
    # three whole-array maxima: numpy's reduction over a last axis of 3 is far slower
    return np.maximum(np.maximum(values[..., 0], values[..., 1]), values[..., 2])


def compare_frames(frame: np.ndarray, reference: np.ndarray, *, phase: float = 0.0, tolerance: int = Thresholds.pixel_tolerance) -> FrameComparison:
    """Compare two (H, W, 4) uint8 frames on RGB."""
    diff = _rgb_abs_difference(frame, reference)
    error = _largest(diff)
    samples = diff.shape[0] * diff.shape[1] * min(diff.shape[2], 3)  # the RGB ones (alpha's are 0 here)
    mse = float(np.square(diff, dtype=np.int32).sum(dtype=np.int64)) / samples
    return FrameComparison(phase=phase, psnr=psnr_from_mse(mse), max_error=int(error.max()), differing_share=float(np.count_nonzero(error > tolerance)) / error.size)


def heat_ramp(full_scale: int = 64) -> np.ndarray:
    """(256, 4) uint8: the heat map's colour for each difference d in 0..255 steps:
    ``s = min(d / full_scale, 1)``, R = 3s, G = 3s - 1, B = 3s - 2, each clipped to
    [0, 1]; opaque."""
    s = np.minimum(np.arange(256) / float(full_scale), 1.0)
    ramp = np.stack([3 * s, 3 * s - 1, 3 * s - 2], axis=1)
    out = np.full((256, 4), 255, dtype=np.uint8)
    out[:, :3] = np.round(np.clip(ramp, 0.0, 1.0) * 255.0)
    return out


_HEAT_RAMP = heat_ramp()


def heat_map(frame: np.ndarray, reference: np.ndarray, *, full_scale: int = 64) -> np.ndarray:
    """(H, W, 4) uint8: black where equal, then red, yellow and white as the largest RGB
    difference d grows to ``full_scale`` steps (:func:`heat_ramp`)."""
    ramp = _HEAT_RAMP if full_scale == 64 else heat_ramp(full_scale)
    return ramp[max_channel_error(frame, reference)]


def montage(rows: list[tuple[np.ndarray, np.ndarray]], *, gap: int = 4) -> np.ndarray:
    """One row per phase: the student's frame, the reference, the heat map; opaque, on grey."""
    height, width = rows[0][0].shape[:2]
    out = np.full((len(rows) * (height + gap) - gap, 3 * width + 2 * gap, 4), 128, dtype=np.uint8)
    out[..., 3] = 255
    for i, (frame, reference) in enumerate(rows):
        top = i * (height + gap)
        for j, tile in enumerate((frame, reference, heat_map(frame, reference))):
            left = j * (width + gap)
            out[top : top + height, left : left + width, :3] = tile[..., :3]
    return out
