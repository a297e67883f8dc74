r"""KHR_materials_sheen's lobe in numpy and its directional albedo table
(docs/reference/lighting.md#material-extensions).

The sheen is the "Charlie" microfibre lobe of Conty Estevez and Kulla (2017), with
:math:`\alpha = r^2` for the sheen roughness ``r`` (clamped to :data:`MIN_SHEEN_ROUGHNESS`),
as the Khronos sample viewer draws it:

.. math::
    D = \frac{(2 + 1/\alpha)\,\sin^{1/\alpha}\theta_h}{2\pi},\qquad
    V = \frac{1}{(1 + \Lambda(n \cdot v) + \Lambda(n \cdot l))\, 4\,(n \cdot v)(n \cdot l)},\qquad
    f_{sheen} = c_{sheen}\, D\, V

with the extension's fitted :math:`\Lambda` (:func:`charlie_lambda`). Its directional
albedo :math:`E(n \cdot v, r) = \int D V (n \cdot l)\, dl` scales the layers below
(``1 - max(c_sheen) E``) and is the share of a uniform light the sheen reflects.
:func:`sheen_albedo_table` integrates it over the half vector,
:math:`dl = 4 (v \cdot h)\, dh`, so that the peaked distribution of a small roughness is
resolved: :math:`E = \int D \sin\theta_h (v \cdot h) / ((1 + \Lambda_v + \Lambda_l)(n \cdot v))\, d\theta_h\, d\phi_h`.
"""

from __future__ import annotations

import numpy as np

MIN_SHEEN_ROUGHNESS = 0.07
"""The smallest sheen roughness drawn: below it the lobe is narrower than the table resolves."""

# the extension's fit of Lambda's exponent, between alpha 0 and 1 (KHR_materials_sheen, "Sheen visibility")
_FIT_AT_0 = (21.5473, 3.82987, 0.19823, -1.97760, -4.32054)
_FIT_AT_1 = (25.3245, 3.32435, 0.16801, -1.27393, -4.85967)


def sheen_alpha(roughness):
    """``max(r, 0.07)²``."""
    return np.maximum(np.asarray(roughness, np.float64), MIN_SHEEN_ROUGHNESS) ** 2


def charlie_distribution(nh, alpha):
    """D of the module docstring; ``nh`` the cosine of the half vector's angle."""
    sin2 = np.maximum(1.0 - np.asarray(nh, np.float64) ** 2, 0.0)
    return (2.0 + 1.0 / alpha) * sin2 ** (0.5 / alpha) / (2.0 * np.pi)


def _exponent(x, alpha):
    t = (1.0 - alpha) ** 2
    a, b, c, d, e = (lo + (hi - lo) * t for lo, hi in zip(_FIT_AT_0, _FIT_AT_1))
    return a / (1.0 + b * np.power(x, c)) + d * x + e


def charlie_lambda(cos_theta, alpha):
    """Λ(cos θ): ``exp(l(cos θ))`` below 1/2, ``exp(2 l(1/2) - l(1 - cos θ))`` above."""
    x = np.abs(np.asarray(cos_theta, np.float64))
    return np.where(x < 0.5, np.exp(_exponent(x, alpha)), np.exp(2.0 * _exponent(0.5, alpha) - _exponent(1.0 - x, alpha)))


def charlie_visibility(nl, nv, alpha):
    """V of the module docstring (0 where n.l or n.v is 0)."""
    nl, nv = np.asarray(nl, np.float64), np.asarray(nv, np.float64)
    denominator = (1.0 + charlie_lambda(nv, alpha) + charlie_lambda(nl, alpha)) * 4.0 * nv * nl
    return np.where(denominator > 0, 1.0 / np.where(denominator > 0, denominator, 1.0), 0.0)


def sheen_albedo(nv, roughness: float, *, steps: int = 128) -> np.ndarray:
    """E(n.v, r) for one roughness and any array of ``nv``, by the half-vector integral of
    the module docstring (midpoint rule, ``steps`` polar by ``steps / 2`` azimuthal cells
    over the hemisphere of half vectors; 128 is within 5e-4 of 1024 down to n.v = 0.03)."""
    alpha = float(sheen_alpha(roughness))
    nv = np.clip(np.asarray(nv, np.float64), 1e-4, 1.0)[..., None, None]
    theta = (np.arange(steps) + 0.5) * (0.5 * np.pi / steps)
    phi = (np.arange(steps // 2) + 0.5) * (2.0 * np.pi / (steps // 2))
    t, p = np.meshgrid(theta, phi, indexing="ij")
    hx, hz = np.sin(t) * np.cos(p), np.cos(t)
    vh = hx * np.sqrt(1.0 - nv * nv) + hz * nv
    nl = 2.0 * vh * hz - nv  # l = reflect(-v, h), v in the xz plane
    weight = charlie_distribution(hz, alpha) * np.sin(t) * vh
    weight = weight / ((1.0 + charlie_lambda(nv, alpha) + charlie_lambda(np.clip(nl, 0.0, 1.0), alpha)) * nv)
    cell = (0.5 * np.pi / steps) * (2.0 * np.pi / (steps // 2))
    return np.sum(np.where((vh > 0) & (nl > 0), weight, 0.0), axis=(-2, -1)) * cell


def sheen_albedo_table(size: int = 16, *, steps: int = 128) -> np.ndarray:
    """(size, size) float32: texel (row j, column i) holds E for n.v = (i + 1/2) / size and
    sheen roughness (j + 1/2) / size, the layout of the split-sum table
    (:func:`bumpkit.maps.environment_light.brdf_lut`), clamped to 1: at grazing angles of
    small roughnesses the fitted lobe reflects more than it receives, and a scaling
    ``1 - max(c_sheen) E`` below 0 would make light negative."""
    nv = (np.arange(size) + 0.5) / size
    rows = [sheen_albedo(nv, (j + 0.5) / size, steps=steps) for j in range(size)]
    return np.minimum(np.array(rows), 1.0).astype(np.float32)


def resample_table(table: np.ndarray, size: int) -> np.ndarray:
    """A (n, n) table over (n.v, roughness) at another size: texel (row j, column i) of the
    (size, size) result is the table read as a shader's bilinear ``texture()`` reads it
    (clamped to the edge) at n.v = (i + 1/2) / size, roughness = (j + 1/2) / size. The
    sheen's 16 x 16 albedo goes into a channel of the 64 x 64 split-sum table this way."""
    table = np.asarray(table, np.float64)
    n = table.shape[0]
    at = np.clip((np.arange(size) + 0.5) / size * n - 0.5, 0.0, n - 1.0)
    low = np.floor(at).astype(int)
    high = np.minimum(low + 1, n - 1)
    f = at - low
    rows = table[low] * (1.0 - f)[:, None] + table[high] * f[:, None]  # along roughness
    return (rows[:, low] * (1.0 - f) + rows[:, high] * f).astype(np.float32)  # along n.v
