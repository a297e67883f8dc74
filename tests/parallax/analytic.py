"""Closed-form ray hits for height fields that vary along t only (the tests' step and ramp).

Along t, GL's bilinear filter makes such a field piecewise linear between texel centres
``t_i = (i + 0.5) / N``; a ray is a straight line ``t(e) = t0 + p e`` in elevation e. So
the gap ``g(e) = e - E(t(e))`` is piecewise linear too, with breaks where t(e) meets a
texel centre, and its first zero below the top of the volume is found exactly by walking
those breaks downwards.
"""

from __future__ import annotations

import numpy as np


def profile(heights_along_t: np.ndarray, scale: float, bias: float):
    """Elevation E(t) of a column of heights (row 0 = t = 0), wrap-around, as a function."""
    h = np.asarray(heights_along_t, dtype=np.float64)
    n = len(h)

    def elevation(t):
        x = np.asarray(t, dtype=np.float64) * n - 0.5
        i = np.floor(x)
        f = x - i
        i = i.astype(int)
        return scale * (h[i % n] * (1 - f) + h[(i + 1) % n] * f) + bias

    return elevation


def first_hit(heights_along_t: np.ndarray, scale: float, bias: float, t0: float, p: float) -> float:
    """The elevation where the ray t(e) = t0 + p e first meets the surface, going down
    from the top of the volume (scale + bias)."""
    n = len(heights_along_t)
    elevation = profile(heights_along_t, scale, bias)
    top, bottom = scale + bias, bias
    breaks = [top, bottom]
    if p != 0.0:
        t_lo, t_hi = sorted((t0 + p * bottom, t0 + p * top))
        k = np.arange(np.floor(t_lo * n - 0.5), np.ceil(t_hi * n - 0.5) + 1)
        centres = (k + 0.5) / n
        breaks += [float(e) for e in (centres - t0) / p if bottom < e < top]
    breaks = sorted(set(breaks), reverse=True)

    def gap(e):
        return e - float(elevation(t0 + p * e))

    upper = breaks[0]
    g_upper = gap(upper)
    if g_upper <= 0.0:
        return upper
    for lower in breaks[1:]:
        g_lower = gap(lower)
        if g_lower <= 0.0:
            return upper + (lower - upper) * g_upper / (g_upper - g_lower)
        upper, g_upper = lower, g_lower
    return bottom


def hits(heights_along_t, scale, bias, uv0: np.ndarray, view_ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Analytic hit (uv (..., 2), elevation (...)) for every pixel (uv0 (..., 2), view_ts
    (..., 3)); the field varies along t only, so the hit's elevation depends on t alone
    and u follows as u0 + e v.x / v.z."""
    t0 = uv0[..., 1].ravel()
    p = (-view_ts[..., 1] / view_ts[..., 2]).ravel()
    e = np.array([first_hit(heights_along_t, scale, bias, t, pp) for t, pp in zip(t0, p)]).reshape(uv0.shape[:-1])
    uv = np.stack([uv0[..., 0] + e * view_ts[..., 0] / view_ts[..., 2], uv0[..., 1] + e * -view_ts[..., 1] / view_ts[..., 2]],
                  axis=-1)
    return uv, e


def hit_t(heights_along_t, scale, bias, uv0: np.ndarray, view_ts: np.ndarray) -> np.ndarray:
    """The t of :func:`hits`."""
    return hits(heights_along_t, scale, bias, uv0, view_ts)[0][..., 1]
