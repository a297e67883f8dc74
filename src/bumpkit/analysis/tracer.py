r"""Rays against the height field, by sampling and bisection (numba).

View rays (:func:`trace`): a ray crossing the polygon at ``uv0`` is at elevation e above
``uv0 + e * per_elevation`` (``per_elevation = (v.x, -v.y) / v.z`` for the tangent-space
view vector v). It enters the relief volume at its top, ``scale + bias``, and the first
point where it is no longer above the surface, ``e <= scale h(uv(e)) + bias``, is the
hit. The ray is sampled in elevation steps whose footprint is at most ``step_texels``
texels (1/8 by default: finer than the bilinear surface can turn), then the bracketing
step is bisected to float64 precision. It is a reference, not a real-time method:
thousands of lookups per ray.

Shadow rays (:func:`shadowed`): from a surface point towards the light
(``per_elevation`` of the light vector) up to the top of the volume, sampled the same
way; blocked where the surface rises above the ray.
"""

from __future__ import annotations

import math

import numpy as np

from bumpkit.analysis.height_field import HeightField
from bumpkit.numba_cache import njit_cached

_MIN_STEPS = 64  # elevation steps over the volume's depth even for head-on rays


@njit_cached(nogil=True)
def _height(heights, u, v):
    rows, cols = heights.shape
    x = u * cols - 0.5
    y = v * rows - 0.5
    x0 = math.floor(x)
    y0 = math.floor(y)
    fx = x - x0
    fy = y - y0
    xa = int(x0) % cols
    ya = int(y0) % rows
    xb = (xa + 1) % cols
    yb = (ya + 1) % rows
    top = heights[ya, xa] * (1.0 - fx) + heights[ya, xb] * fx
    bottom = heights[yb, xa] * (1.0 - fx) + heights[yb, xb] * fx
    return top * (1.0 - fy) + bottom * fy


@njit_cached(nogil=True)
def _step(scale, pu, pv, cols, rows, step_texels):
    footprint = max(abs(pu) * cols, abs(pv) * rows)
    de = scale / _MIN_STEPS
    if footprint * de > step_texels:
        de = step_texels / footprint
    return max(de, 1e-12)


@njit_cached(nogil=True)
def _trace(heights, scale, bias, uv0, per_e, step_texels, out_uv, out_e):
    rows, cols = heights.shape
    top = scale + bias
    for k in range(uv0.shape[0]):
        u0, v0 = uv0[k, 0], uv0[k, 1]
        pu, pv = per_e[k, 0], per_e[k, 1]
        de = _step(scale, pu, pv, cols, rows, step_texels)
        above = top
        hit = top
        if top - (scale * _height(heights, u0 + top * pu, v0 + top * pv) + bias) > 0.0:
            while True:
                below = max(above - de, bias)
                gap = below - (scale * _height(heights, u0 + below * pu, v0 + below * pv) + bias)
                if gap <= 0.0 or below <= bias:
                    for _ in range(60):
                        mid = 0.5 * (above + below)
                        if mid - (scale * _height(heights, u0 + mid * pu, v0 + mid * pv) + bias) > 0.0:
                            above = mid
                        else:
                            below = mid
                        if above - below < 1e-13:
                            break
                    hit = 0.5 * (above + below)
                    break
                above = below
        out_e[k] = hit
        out_uv[k, 0] = u0 + hit * pu
        out_uv[k, 1] = v0 + hit * pv


@njit_cached(nogil=True)
def _shadowed(heights, scale, bias, uv, e0, per_e, step_texels, out):
    rows, cols = heights.shape
    top = scale + bias
    tolerance = 1e-9 + 1e-7 * scale
    for k in range(uv.shape[0]):
        pu, pv = per_e[k, 0], per_e[k, 1]
        de = _step(scale, pu, pv, cols, rows, step_texels)
        blocked = False
        rise = de
        while e0[k] + rise < top:
            e = e0[k] + rise
            u = uv[k, 0] + rise * pu
            v = uv[k, 1] + rise * pv
            if scale * _height(heights, u, v) + bias > e + tolerance:
                blocked = True
                break
            rise += de
        out[k] = blocked


def _per_elevation(direction: np.ndarray, min_cos: float = 1e-6) -> np.ndarray:
    d = np.asarray(direction, dtype=np.float64).reshape(-1, 3)
    z = np.maximum(d[:, 2], min_cos)
    return np.stack([d[:, 0] / z, -d[:, 1] / z], axis=-1)


def trace(field: HeightField, uv0: np.ndarray, view_ts: np.ndarray, *, step_texels: float = 0.125
          ) -> tuple[np.ndarray, np.ndarray]:
    """The first hit of each view ray with the height field.

    ``uv0`` (..., 2): where the rays cross the polygon; ``view_ts`` (..., 3): unit vectors
    from the surface to the eye in tangent space (z > 0). Returns ``(hit_uv (..., 2),
    hit_elevation (...))``; hit_uv is not wrapped into [0, 1).
    """
    uv0 = np.asarray(uv0, dtype=np.float64)
    shape = uv0.shape[:-1]
    flat_uv = np.ascontiguousarray(uv0.reshape(-1, 2))
    per_e = np.ascontiguousarray(_per_elevation(view_ts))
    out_uv = np.empty_like(flat_uv)
    out_e = np.empty(len(flat_uv))
    heights = np.ascontiguousarray(field.heights, dtype=np.float64)
    _trace(heights, float(field.scale), float(field.bias), flat_uv, per_e, float(step_texels), out_uv, out_e)
    return out_uv.reshape(*shape, 2), out_e.reshape(shape)


def shadowed(field: HeightField, uv: np.ndarray, elevation: np.ndarray, light_ts: np.ndarray, *,
             step_texels: float = 0.125) -> np.ndarray:
    """Whether the height field blocks the light at surface points (uv, elevation).

    ``light_ts``: unit vectors towards the light in tangent space, (3,) or (..., 3); a
    light at or below the polygon's plane (z <= 0) counts as blocked.
    """
    uv = np.asarray(uv, dtype=np.float64)
    shape = uv.shape[:-1]
    flat_uv = np.ascontiguousarray(uv.reshape(-1, 2))
    light = np.broadcast_to(np.asarray(light_ts, dtype=np.float64), (*shape, 3)).reshape(-1, 3)
    e0 = np.ascontiguousarray(np.broadcast_to(np.asarray(elevation, dtype=np.float64), shape).reshape(-1))
    out = np.zeros(len(flat_uv), dtype=np.bool_)
    heights = np.ascontiguousarray(field.heights, dtype=np.float64)
    _shadowed(heights, float(field.scale), float(field.bias), flat_uv, e0, np.ascontiguousarray(_per_elevation(light)),
              float(step_texels), out)
    out |= light[:, 2] <= 0.0
    return out.reshape(shape)
