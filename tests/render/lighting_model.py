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


def blinn_phong_terms(normal, l, h, shininess, lighting: Lighting = Lighting()):
    """(I_amb + I_diff, I_spec) without the maps' colours (the Gouraud path's dc, sc)."""
    lt = lighting
    nn = normalize(normal)
    diffuse = np.multiply(lt.kamb, lt.lamb) + max(float(nn @ normalize(l)), 0.0) * np.multiply(lt.kdiff, lt.ldiff)
    specular = max(float(nn @ normalize(h)), 0.0) ** shininess * np.multiply(lt.kspec, lt.lspec)
    return diffuse, specular


def blinn_phong(albedo, normal, l, h, mask=1.0, lighting: Lighting = Lighting(), *, specular=(1.0, 1.0, 1.0, 1.0), shininess=None):
    """docs/lecture/01-lighting.md, term for term as shaders/common/lighting.glsl; returns RGBA."""
    diffuse, spec = blinn_phong_terms(normal, l, h, lighting.kshi if shininess is None else shininess, lighting)
    return np.asarray(albedo) * diffuse + mask * np.asarray(specular) * spec
