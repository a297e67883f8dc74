"""The lighting core and the ggsample09 vertex stage evaluated in numpy, for comparisons."""

from __future__ import annotations

import numpy as np

from bumpkit.render.material import Lighting


def normalize(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def sphere_basis(n):
    """Rows t, b, n of the lecture's sphere tangent frame."""
    n = normalize(n)
    t = normalize(np.array([n[2], 0.0, -n[0]]))
    b = np.cross(n, t)
    return np.stack([t, b, n])


def blinn_phong(albedo, normal, l, h, mask=1.0, lighting: Lighting = Lighting()):
    """techniques.md §1, term for term as shaders/common/lighting.glsl; returns RGBA."""
    lt = lighting
    nn = normalize(normal)
    iamb = np.multiply(lt.kamb, lt.lamb)
    idiff = max(float(nn @ normalize(l)), 0.0) * np.multiply(lt.kdiff, lt.ldiff)
    ispec = max(float(nn @ normalize(h)), 0.0) ** lt.kshi * np.multiply(lt.kspec, lt.lspec)
    return np.asarray(albedo) * (iamb + idiff) + mask * ispec
