"""glTF 2.0's metallic-roughness BRDF in numpy, written from the specification (Appendix B)
independently of the shaders, for pixel comparisons.

With base colour c, metallic m, perceptual roughness r (clamped to 0.03 as the shader
does), alpha = r^2 and unit n, l, v, h = normalize(l + v), dot products clamped to [0, 1]:
c_diff = c (1 - m), f0 = 0.04 (1 - m) + c m, F = f0 + (1 - f0) (1 - v.h)^5,
D = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2), and Smith's height-correlated
visibility Vis = 0.5 / (n.l sqrt((n.v)^2 (1 - alpha^2) + alpha^2) + n.v sqrt((n.l)^2 (1 - alpha^2) + alpha^2)).
"""

from __future__ import annotations

import numpy as np

MIN_ROUGHNESS = 0.03


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def brdf(n, l, v, base_rgb, metallic: float, roughness: float) -> np.ndarray:
    """f(l, v) of the metallic-roughness model, RGB."""
    n, l, v = unit(n), unit(l), unit(v)
    h = unit(l + v)
    nl, nv = np.clip(n @ l, 0, 1), np.clip(n @ v, 0, 1)
    nh, vh = np.clip(n @ h, 0, 1), np.clip(v @ h, 0, 1)
    c = np.asarray(base_rgb, dtype=np.float64)
    alpha = np.clip(roughness, MIN_ROUGHNESS, 1.0) ** 2
    a2 = alpha * alpha
    f0 = 0.04 * (1 - metallic) + c * metallic
    fresnel = f0 + (1 - f0) * (1 - vh) ** 5
    distribution = a2 / (np.pi * (nh * nh * (a2 - 1) + 1) ** 2)
    total = nl * np.sqrt(nv * nv * (1 - a2) + a2) + nv * np.sqrt(nl * nl * (1 - a2) + a2)
    visibility = 0.5 / total if total > 0 else 0.0
    return (1 - fresnel) * c * (1 - metallic) / np.pi + fresnel * distribution * visibility


def punctual(n, l, v, base_rgb, metallic, roughness, irradiance) -> np.ndarray:
    """What a directional light of irradiance E from l reflects towards v: f E max(n.l, 0)."""
    return brdf(n, l, v, base_rgb, metallic, roughness) * irradiance * max(float(unit(n) @ unit(l)), 0.0)


def split_sum_lookup(lut: np.ndarray, nv: float, roughness: float) -> np.ndarray:
    """(A, B) as the shader's bilinear texture() of the table at (n.v, roughness), clamped to the edge."""
    size = lut.shape[0]
    x = np.clip(nv * size - 0.5, 0, size - 1)
    y = np.clip(roughness * size - 0.5, 0, size - 1)
    x0, y0 = int(np.floor(x)), int(np.floor(y))
    x1, y1 = min(x0 + 1, size - 1), min(y0 + 1, size - 1)
    fx, fy = x - x0, y - y0
    top = lut[y0, x0] * (1 - fx) + lut[y0, x1] * fx
    bottom = lut[y1, x0] * (1 - fx) + lut[y1, x1] * fx
    return top * (1 - fy) + bottom * fy


def uniform_environment_light(lut, n, v, base_rgb, metallic, roughness, radiance) -> np.ndarray:
    """What a uniform environment of this radiance reflects (the split sum with
    Fdez-Aguera's multiple scattering, as shaders/common/pbr.glsl writes it, the
    prefiltered radiance and E / pi both equal to the radiance)."""
    nv = float(np.clip(unit(n) @ unit(v), 0, 1))
    a, b = split_sum_lookup(lut, nv, roughness)
    c = np.asarray(base_rgb, np.float64)
    f0 = 0.04 * (1 - metallic) + c * metallic
    k_s = f0 + (np.maximum(1 - roughness, f0) - f0) * (1 - nv) ** 5
    fss_ess = k_s * a + b
    ems = 1 - (a + b)
    f_avg = f0 + (1 - f0) / 21
    fms_ems = ems * fss_ess * f_avg / (1 - f_avg * ems)
    k_d = c * (1 - metallic) * (1 - fss_ess - fms_ems)
    return (fss_ess + fms_ems + k_d) * radiance
