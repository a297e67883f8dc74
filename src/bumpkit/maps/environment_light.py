r"""Image-based lighting maps in numpy: an environment's diffuse irradiance (spherical
harmonics), its radiance prefiltered for GGX, the split-sum BRDF table, and the built-in
studio environment. No OpenGL; the renderer uploads what these return
(:mod:`bumpkit.render.environment`).

**Equirectangular convention.** An environment is radiance ``(H, W, 3)`` float32, linear,
row 0 at the top (+y, up). World direction :math:`d = (x, y, z)` lies at

.. math::

    u = \tfrac12 + \frac{\operatorname{atan2}(x, -z)}{2\pi}, \qquad v = \frac{\arccos y}{\pi},

so the picture's middle column is what a camera looking down -z sees, +x a quarter to the
right. ``shaders/common/environment.glsl`` uses the same mapping.

**Split sum** (Karis 2013, with Fdez-Agüera's multiple scattering in the shader): the
specular environment light is :math:`\mathrm{prefiltered}(r, \rho) \cdot (F_0 A + B)`,
where level :math:`k` of the prefiltered chain is the radiance convolved with the GGX lobe
of roughness :math:`\rho = k / (L - 1)` (with :math:`n = v = r`) and :math:`(A, B)` come
from :func:`brdf_lut`. The diffuse light is :math:`c_{diff} E(n) / \pi` with :math:`E` the
irradiance, from nine spherical-harmonic coefficients (Ramamoorthi and Hanrahan 2001).
"""

from __future__ import annotations

import numpy as np

MIN_ROUGHNESS = 0.03
"""The shader's clamp of the perceptual roughness (``shaders/common/pbr.glsl``)."""
LOD_BIAS = 0.5
"""Filtered importance sampling reads half a level blurrier than the samples' solid angle:
no sample pattern from a sharp light, the lobe within a few % (tests/maps)."""

_SH_BAND = np.array([1.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 0.25, 0.25, 0.25, 0.25, 0.25])
"""A_l / pi per coefficient: the clamped cosine's convolution, divided by pi (E / pi)."""


# --- directions ---------------------------------------------------------------------------

def equirect_directions(height: int, width: int) -> np.ndarray:
    """Unit world directions (H, W, 3) float64 of the texel centres of an equirect image."""
    theta = np.pi * (np.arange(height) + 0.5) / height
    phi = 2.0 * np.pi * ((np.arange(width) + 0.5) / width - 0.5)
    st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
    return np.stack(np.broadcast_arrays(st * np.sin(phi)[None, :], ct, -st * np.cos(phi)[None, :]), axis=-1)


def equirect_solid_angles(height: int, width: int) -> np.ndarray:
    """Solid angle (H, 1) of each row's texels: (2 pi / W) (cos theta_top - cos theta_bottom)."""
    edges = np.cos(np.pi * np.arange(height + 1) / height)
    return (2.0 * np.pi / width) * (edges[:-1] - edges[1:])[:, None]


def direction_to_uv(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(u, v) in [0, 1] of unit directions (..., 3), as above."""
    u = 0.5 + np.arctan2(d[..., 0], -d[..., 2]) / (2.0 * np.pi)
    v = np.arccos(np.clip(d[..., 1], -1.0, 1.0)) / np.pi
    return u, v


def sample_equirect(image: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Bilinear lookup (..., C) in an equirect image: u wraps, v clamps to the edge rows."""
    h, w = image.shape[:2]
    u, v = direction_to_uv(d)
    x, y = u * w - 0.5, np.clip(v * h - 0.5, 0.0, h - 1.0)
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    x0 = x0.astype(np.int64) % w
    x1 = (x0 + 1) % w
    y0 = y0.astype(np.int64)
    y1 = np.minimum(y0 + 1, h - 1)
    top = image[y0, x0] * (1.0 - fx) + image[y0, x1] * fx
    bottom = image[y1, x0] * (1.0 - fx) + image[y1, x1] * fx
    return top * (1.0 - fy) + bottom * fy


def halve(image: np.ndarray) -> np.ndarray:
    """A 2 x 2 box-filtered equirect image (even sizes; an odd last row or column is kept)."""
    h, w = image.shape[:2]
    image = image[: h - h % 2 or h, : w - w % 2 or w]
    if image.shape[0] >= 2:
        image = 0.5 * (image[0::2] + image[1::2])
    if image.shape[1] >= 2:
        image = 0.5 * (image[:, 0::2] + image[:, 1::2])
    return image


def radiance_pyramid(radiance: np.ndarray, smallest: int = 8) -> list[np.ndarray]:
    """The radiance and its halvings down to ``smallest`` texels wide, float64."""
    levels = [np.asarray(radiance, dtype=np.float64)]
    while levels[-1].shape[1] > smallest and levels[-1].shape[0] >= 2:
        levels.append(halve(levels[-1]))
    return levels


def sample_pyramid(pyramid: list[np.ndarray], d: np.ndarray, lod: np.ndarray) -> np.ndarray:
    """Trilinear lookup: bilinear in the two pyramid levels around ``lod``, blended."""
    lod = np.clip(lod, 0.0, len(pyramid) - 1.0)
    low = np.floor(lod).astype(np.int64)
    out = np.zeros(d.shape[:-1] + (pyramid[0].shape[2],))
    for k in np.unique(low):
        pick = low == k
        frac = (lod[pick] - k)[:, None]
        value = sample_equirect(pyramid[k], d[pick])
        if k + 1 < len(pyramid):
            value = value * (1.0 - frac) + sample_equirect(pyramid[k + 1], d[pick]) * frac
        out[pick] = value
    return out


# --- spherical harmonics --------------------------------------------------------------------

def sh9_basis(d: np.ndarray) -> np.ndarray:
    """The nine real spherical harmonics of bands 0-2 at unit directions (..., 3) -> (..., 9)."""
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    return np.stack([
        np.full_like(x, 0.282095),
        0.488603 * y, 0.488603 * z, 0.488603 * x,
        1.092548 * x * y, 1.092548 * y * z, 0.315392 * (3.0 * z * z - 1.0), 1.092548 * x * z,
        0.546274 * (x * x - y * y),
    ], axis=-1)


def sh9_irradiance(radiance: np.ndarray) -> np.ndarray:
    r"""(9, 3) float32 coefficients :math:`c_i` with :math:`E(n) / \pi = \sum_i c_i Y_i(n)`:
    the radiance projected on :math:`Y_i` (:math:`L_i = \int L Y_i \, d\omega`, summed over
    the texels with their solid angles) times :math:`A_l / \pi` (1, 2/3, 1/4). A uniform
    radiance :math:`L` gives :math:`E / \pi = L` everywhere."""
    h, w = radiance.shape[:2]
    basis = sh9_basis(equirect_directions(h, w))
    weights = np.broadcast_to(equirect_solid_angles(h, w), (h, w))
    projected = np.einsum("hwi,hwc,hw->ic", basis, np.asarray(radiance, np.float64), weights)
    return (projected * _SH_BAND[:, None]).astype(np.float32)


def sh9_evaluate(coefficients: np.ndarray, d: np.ndarray) -> np.ndarray:
    """:math:`E(n) / \\pi` (..., 3) at unit directions: the sum above, clamped at 0."""
    return np.maximum(sh9_basis(d) @ np.asarray(coefficients, np.float64), 0.0)


# --- GGX ------------------------------------------------------------------------------------

def hammersley(count: int) -> np.ndarray:
    """(count, 2) points (i / count, radical inverse of i in base 2): a low-discrepancy set."""
    i = np.arange(count, dtype=np.uint32)
    bits = i.copy()
    bits = ((bits << 16) | (bits >> 16)) & 0xFFFFFFFF
    bits = ((bits & 0x55555555) << 1) | ((bits & 0xAAAAAAAA) >> 1)
    bits = ((bits & 0x33333333) << 2) | ((bits & 0xCCCCCCCC) >> 2)
    bits = ((bits & 0x0F0F0F0F) << 4) | ((bits & 0xF0F0F0F0) >> 4)
    bits = ((bits & 0x00FF00FF) << 8) | ((bits & 0xFF00FF00) >> 8)
    return np.stack([(i + 0.5) / count, bits.astype(np.float64) / 2.0**32], axis=1)


def ggx_half_vectors(count: int, alpha: float) -> np.ndarray:
    """(count, 3) half vectors around +z distributed as GGX's D(h) (h.z):
    phi = 2 pi xi_1, cos theta = sqrt((1 - xi_2) / (1 + (alpha^2 - 1) xi_2))."""
    xi = hammersley(count)
    phi = 2.0 * np.pi * xi[:, 0]
    cos_t = np.sqrt((1.0 - xi[:, 1]) / (1.0 + (alpha * alpha - 1.0) * xi[:, 1]))
    sin_t = np.sqrt(np.maximum(1.0 - cos_t * cos_t, 0.0))
    return np.stack([sin_t * np.cos(phi), sin_t * np.sin(phi), cos_t], axis=1)


def ggx_distribution(nh: np.ndarray, alpha: float) -> np.ndarray:
    a2 = alpha * alpha
    return a2 / (np.pi * (nh * nh * (a2 - 1.0) + 1.0) ** 2)


def smith_visibility(nl: np.ndarray, nv: np.ndarray, alpha: float) -> np.ndarray:
    """Smith's height-correlated G / (4 n.l n.v), as the shader's ``pbr_visibility``."""
    a2 = alpha * alpha
    total = nl * np.sqrt(nv * nv * (1.0 - a2) + a2) + nv * np.sqrt(nl * nl * (1.0 - a2) + a2)
    return np.where(total > 0.0, 0.5 / np.where(total > 0.0, total, 1.0), 0.0)


def roughness_alpha(roughness: float) -> float:
    return float(np.clip(roughness, MIN_ROUGHNESS, 1.0)) ** 2


def brdf_lut(size: int = 64, samples: int = 1024) -> np.ndarray:
    r"""The split-sum table (size, size, 2) float32: texel (row j, column i) holds
    :math:`(A, B)` for :math:`n \cdot v = (i + \frac12) / size` and roughness
    :math:`(j + \frac12) / size`, with

    .. math::

        \int f_{spec}\, (n \cdot l)\, dl = F_0 A + B, \qquad
        A = \langle (1 - F_c)\, w \rangle,\ B = \langle F_c\, w \rangle,\
        F_c = (1 - v \cdot h)^5,\ w = \frac{4\, Vis\, (n \cdot l)(v \cdot h)}{n \cdot h}

    averaged over GGX-distributed half vectors (the same D and Vis as the shader)."""
    out = np.zeros((size, size, 2), np.float64)
    nv = (np.arange(size) + 0.5) / size
    v = np.stack([np.sqrt(1.0 - nv * nv), np.zeros_like(nv), nv], axis=1)  # (size, 3)
    for j in range(size):
        alpha = roughness_alpha((j + 0.5) / size)
        h = ggx_half_vectors(samples, alpha)                                # (S, 3)
        vh = v @ h.T                                                        # (size, S)
        l_z = 2.0 * vh * h[None, :, 2] - v[:, None, 2]
        nl = np.clip(l_z, 0.0, 1.0)
        vh_c = np.clip(vh, 0.0, 1.0)
        weight = 4.0 * smith_visibility(nl, nv[:, None], alpha) * nl * vh_c / h[None, :, 2]
        fc = (1.0 - vh_c) ** 5
        out[j, :, 0] = np.mean((1.0 - fc) * weight, axis=1)
        out[j, :, 1] = np.mean(fc * weight, axis=1)
    return out.astype(np.float32)


def _tangent_frames(r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    up = np.where(np.abs(r[:, 1:2]) < 0.999, np.array([[0.0, 1.0, 0.0]]), np.array([[1.0, 0.0, 0.0]]))
    t = np.cross(up, r)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    return t, np.cross(r, t)


def prefilter_ggx(radiance: np.ndarray, *, levels: int = 6, width: int = 256, samples: int = 128) -> list[np.ndarray]:
    r"""The specular chain: ``levels`` equirect images (float32), level ``k`` of
    ``width / 2^k`` by half that, the radiance convolved with the GGX lobe of roughness
    ``k / (levels - 1)`` about the reflection direction :math:`r` (:math:`n = v = r`):

    .. math::

        P(r) = \frac{\sum_i L(l_i)\, (r \cdot l_i)}{\sum_i r \cdot l_i}, \qquad
        l_i = 2 (r \cdot h_i) h_i - r,

    over GGX half vectors :math:`h_i` around :math:`r`, each read from the radiance's
    pyramid at the level whose texels match the sample's solid angle
    :math:`1 / (N\, D / 4)` (filtered importance sampling, Křivánek and Colbert 2008), so a
    few samples give a smooth result. Level 0 is the radiance itself at that size."""
    pyramid = radiance_pyramid(radiance)
    h0, w0 = pyramid[0].shape[:2]
    texel_solid_angle = 2.0 * np.pi * np.pi / (h0 * w0)
    out = []
    for k in range(levels):
        w = max(width >> k, 4)
        h = max(w // 2, 2)
        directions = equirect_directions(h, w).reshape(-1, 3)
        if k == 0:
            lod = np.full(len(directions), max(np.log2(w0 / w), 0.0))
            out.append(sample_pyramid(pyramid, directions, lod).reshape(h, w, 3).astype(np.float32))
            continue
        alpha = roughness_alpha(k / (levels - 1))
        half = ggx_half_vectors(samples, alpha)
        pdf = ggx_distribution(half[:, 2], alpha) / 4.0
        sample_lod = np.maximum(0.5 * np.log2(1.0 / (samples * pdf * texel_solid_angle)) + LOD_BIAS, 0.0)
        t, b = _tangent_frames(directions)
        total = np.zeros((len(directions), 3))
        weights = np.zeros((len(directions), 1))
        for (hx, hy, hz), lod in zip(half, sample_lod):  # one lobe sample for every texel at a time
            hv = hx * t + hy * b + hz * directions
            l = 2.0 * hz * hv - directions  # r.h = hz: h is expressed in r's frame
            nl = 2.0 * hz * hz - 1.0
            if nl <= 0.0:
                continue
            total += nl * sample_pyramid(pyramid, l, np.full(len(l), lod))
            weights += nl
        level = total / np.maximum(weights, 1e-12)
        out.append(level.reshape(h, w, 3).astype(np.float32))
    return out


# --- the built-in environment -----------------------------------------------------------------

def _lobe(d: np.ndarray, towards, radius_deg: float) -> np.ndarray:
    """A soft-edged round light: 1 within ``radius``, falling off as exp(-(angle / radius)^8)."""
    axis = np.asarray(towards, np.float64)
    axis /= np.linalg.norm(axis)
    angle = np.arccos(np.clip(d @ axis, -1.0, 1.0))
    return np.exp(-(angle / np.radians(radius_deg)) ** 8)


def studio_environment(width: int = 512) -> np.ndarray:
    """bumpkit's default environment, (width / 2, width, 3) float32 linear radiance, made
    in code (the same on every machine): a soft sky from a pale horizon (0.9) to a blue
    zenith (0.45, 0.6, 0.85), a grey floor (0.18) below a blurred horizon line, a large key
    softbox up to the front right (radiance 8), a fill on the left (2.5) and a strip light
    behind (4), so that metals have highlights and a horizon to reflect."""
    height = width // 2
    d = equirect_directions(height, width)
    y = d[..., 1:2]
    horizon = np.array([0.95, 0.93, 0.9])
    zenith = np.array([0.45, 0.6, 0.85])
    floor = np.array([0.2, 0.18, 0.16])
    sky = horizon + (zenith - horizon) * np.sqrt(np.clip(y, 0.0, 1.0))
    ground = floor + (horizon * 0.5 - floor) * np.exp(-np.clip(-y, 0.0, 1.0) * 12.0)
    blend = 0.5 + 0.5 * np.tanh(y * 40.0)
    radiance = sky * blend + ground * (1.0 - blend)
    radiance = radiance + 8.0 * _lobe(d, (0.55, 0.6, 0.6), 14.0)[..., None] * np.array([1.0, 0.97, 0.92])
    radiance = radiance + 2.5 * _lobe(d, (-0.8, 0.3, 0.4), 22.0)[..., None] * np.array([0.9, 0.95, 1.0])
    radiance = radiance + 4.0 * _lobe(d, (0.0, 0.45, -1.0), 9.0)[..., None]
    return radiance.astype(np.float32)
