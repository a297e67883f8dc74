"""glTF metallic-roughness values in the lecture's Blinn-Phong terms (docs/lecture/01-lighting.md).

bumpkit lights with Blinn-Phong, so a glTF material (base colour ``c``, metallic ``m``,
roughness ``r``) is mapped onto K_diff, K_spec and K_shi by this rule:

.. math::
    K_{diff} = c\\,(1 - m), \\qquad
    K_{spec} = 0.04\\,(1 - m) + c\\,m, \\qquad
    K_{shi} = \\operatorname{clamp}\\left(\\frac{2}{\\alpha^2} - 2,\\ 1,\\ 1024\\right),
    \\ \\alpha = r^2

Dielectrics reflect about 4 % at normal incidence and metals reflect their base colour
(the ``F0`` of the metallic-roughness model). The exponent is the Blinn-Phong lobe that
matches a Beckmann distribution of roughness ``α`` (``n = 2/α² - 2``), with glTF's
perceptual roughness squared as ``α``; the clamp keeps rough surfaces at a broad lobe
(exponent 1 at r = 1) and mirror-like ones finite. The same functions work per texel on
arrays, for maps.
"""

from __future__ import annotations

import numpy as np

DIELECTRIC_F0 = 0.04
MIN_SHININESS = 1.0
MAX_SHININESS = 1024.0


def roughness_to_shininess(roughness):
    """K_shi from glTF roughness: ``clamp(2 / r⁴ - 2, 1, 1024)``; scalar or array."""
    r = np.asarray(roughness, dtype=np.float64)
    alpha2 = np.maximum(r * r, 1e-6) ** 2
    out = np.clip(2.0 / alpha2 - 2.0, MIN_SHININESS, MAX_SHININESS)
    return float(out) if out.ndim == 0 else out


def specular_from_metallic(base_rgb, metallic):
    """K_spec = ``0.04 (1 - m) + c m``; ``base_rgb`` (..., 3), ``metallic`` broadcastable."""
    c = np.asarray(base_rgb, dtype=np.float64)
    m = np.asarray(metallic, dtype=np.float64)[..., None] if np.ndim(metallic) else float(metallic)
    return DIELECTRIC_F0 * (1.0 - m) + c * m


def diffuse_from_metallic(base_rgb, metallic):
    """K_diff = ``c (1 - m)``."""
    c = np.asarray(base_rgb, dtype=np.float64)
    m = np.asarray(metallic, dtype=np.float64)[..., None] if np.ndim(metallic) else float(metallic)
    return c * (1.0 - m)
