"""The parallax family's marches written again in numpy from the shaders' formulas
(``shaders/chunks/parallax_occlusion.frag.glsl``, ``relief.frag.glsl``, ``parallax.frag.glsl``,
``pom_learnopengl_baseline.frag.glsl``, ``height_field_shadow.frag.glsl``), sampling the
same texels with :func:`bumpkit.analysis.bilinear` (GL_LINEAR, repeat), so that explain's
samples can be compared with them one by one. Each returns the samples as
(uv, ray elevation, surface elevation, kind) and the hit (uv, elevation)."""

from __future__ import annotations

import math

import numpy as np

from bumpkit.analysis.height_field import bilinear

MIN_COS = 0.02  # HEIGHT_MIN_COS
SHADOW_MIN_ELEVATION = 0.02


def elevation_of(heights, scale, bias):
    def e(uv):
        return scale * float(bilinear(heights, np.float64(uv[0]), np.float64(uv[1]))) + bias
    return e


def per_elevation(view):
    return np.array([view[0], -view[1]]) / max(view[2], MIN_COS)


def pom(heights, scale, bias, uv0, view, *, min_layers, max_layers, interpolate, refine):
    e_at = elevation_of(heights, scale, bias)
    layers = min(max(math.floor(max_layers + (min_layers - max_layers) * min(max(view[2], 0.0), 1.0) + 0.5), 1), 256)
    step = scale / layers
    pe = per_elevation(view)
    top = scale + bias
    ray, uv = top, uv0 + top * pe
    gap = ray - e_at(uv)
    samples = [(uv.copy(), ray, ray - gap, "layer")]
    previous_gap = gap
    bottom = bias - 0.5 * step
    while gap > 0 and ray > bottom:
        previous_gap = gap
        ray -= step
        uv = uv - step * pe
        gap = ray - e_at(uv)
        samples.append((uv.copy(), ray, ray - gap, "layer"))
    e = ray
    if interpolate and previous_gap > 0 and gap <= 0:
        above, gap_above, below, gap_below = ray + step, previous_gap, ray, gap
        e = above + (below - above) * (gap_above / (gap_above - gap_below))
        samples.append((uv0 + e * pe, e, e_at(uv0 + e * pe), "interpolated"))
        if refine:
            g = e - e_at(uv0 + e * pe)
            if g > 0:
                above, gap_above = e, g
            else:
                below, gap_below = e, g
            e = above + (below - above) * (gap_above / (gap_above - gap_below))
            samples.append((uv0 + e * pe, e, e_at(uv0 + e * pe), "refined"))
    return samples, (uv0 + e * pe, e)


def relief(heights, scale, bias, uv0, view, *, linear_steps, binary_steps):
    e_at = elevation_of(heights, scale, bias)
    pe = per_elevation(view)
    top = scale + bias
    step = scale / linear_steps
    ray = top
    samples = [(uv0 + ray * pe, ray, e_at(uv0 + ray * pe), "layer")]
    above_surface = ray > samples[-1][2]
    i = 0
    while i < linear_steps and above_surface:
        ray -= step
        samples.append((uv0 + ray * pe, ray, e_at(uv0 + ray * pe), "layer"))
        above_surface = ray > samples[-1][2]
        i += 1
    below, above = ray, min(ray + step, top)
    for _ in range(binary_steps):
        mid = 0.5 * (above + below)
        samples.append((uv0 + mid * pe, mid, e_at(uv0 + mid * pe), "binary"))
        if mid > samples[-1][2]:
            above = mid
        else:
            below = mid
    e = 0.5 * (above + below)
    return samples, (uv0 + e * pe, e)


def parallax(heights, scale, bias, uv0, view):
    e = elevation_of(heights, scale, bias)(uv0)
    return [(uv0.copy(), 0.0, e, "lookup")], (uv0 + e * per_elevation(view), e)


def pom_learnopengl(heights, scale, uv0, view, *, min_layers, max_layers, surfaces=None):
    """``surfaces``: the elevations the GPU looked up, sample by sample. The baseline samples
    with texture() inside its loop, whose mip level follows derivatives no numpy model
    has; given the lookups, the march's path and stop are the formulas' (the lookups
    themselves are checked against the mip levels apart)."""
    e_at = elevation_of(heights, scale, -scale)  # depth 1 - h: elevation -depth * scale
    lookups = iter(surfaces) if surfaces is not None else None

    def map_depth_at(uv):
        return -(next(lookups) if lookups is not None else e_at(uv)) / scale

    layers = max_layers + (min_layers - max_layers) * max(view[2], 0.0)
    layer_depth = 1.0 / layers
    delta = np.array([view[0], -view[1]]) / view[2] * scale / layers
    uv, depth = uv0.copy(), 0.0
    map_depth = map_depth_at(uv)
    samples = [(uv.copy(), -depth * scale, -map_depth * scale, "layer")]
    while depth < map_depth:
        uv = uv - delta
        map_depth = map_depth_at(uv)
        depth += layer_depth
        samples.append((uv.copy(), -depth * scale, -map_depth * scale, "layer"))
    previous = uv + delta
    after = map_depth - depth
    before = -samples[-2][2] / scale - depth + layer_depth if len(samples) > 1 else -e_at(previous) / scale - depth + layer_depth
    w = after / (after - before)
    hit_uv = previous * w + uv * (1 - w)
    hit = -(depth - w * layer_depth) * scale
    samples.append((hit_uv, hit, next(lookups) if lookups is not None else e_at(hit_uv), "interpolated"))
    return samples, (hit_uv, hit)


def shadow(heights, scale, bias, uv, e0, light, *, steps, radius, hard, run_per_rise=None):
    """Samples of the shadow ray from ``uv`` (the hit), at elevation ``e0``, towards the
    tangent-space ``light``: n = ceil(steps (1 - h0)) samples at equal rises up to the top of
    the volume, stopping once fully dark or once no later sample can raise the horizon (a
    sample rises at most 1 - h0 above the point). ``e0`` is the caller's: the view-ray
    march's hit elevation where the march ends on the surface (POM's interpolation,
    relief's bisection), the height map at ``uv`` after steep parallax's layer search.
    ``run_per_rise``: 1 / tan of the lowest direction as the GPU computed it (float32
    formulas)."""
    e_at = elevation_of(heights, scale, bias)
    theta = math.asin(min(max(light[2], -1.0), 1.0))
    h0 = (e0 - bias) / scale
    rise = 1.0 - h0
    if theta + radius <= 0 or rise <= 0:
        return []
    n = int(min(max(math.ceil(steps * rise - 1e-4), 1), 256))
    lowest = max(theta - radius, SHADOW_MIN_ELEVATION)
    if run_per_rise is None:
        run_per_rise = 1.0 / math.tan(lowest)
    xy = np.array(light[:2], np.float64)
    across = np.array([xy[0], -xy[1]]) / np.linalg.norm(xy)
    step = rise / n  # in h
    dark = math.tan(theta if hard else min(theta + radius, 1.5707))
    horizon, samples = 0.0, []  # tan alpha
    for i in range(1, n + 1):
        d = i * step * scale * run_per_rise
        surface = e_at(uv + d * across)
        horizon = max(horizon, (surface - e0) / d)
        samples.append((uv + d * across, e0 + i * step * scale, surface, "layer"))
        if horizon > dark or rise * scale <= horizon * (i + 1) * step * scale * run_per_rise:
            break
    return samples
