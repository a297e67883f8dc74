r"""Height fields from normal maps: Frankot-Chellappa integration in the Fourier domain.

A normal map gives the slopes of the surface at every texel; integrating them back is a
least-squares problem, because measured slopes are rarely exactly integrable. For a
tileable map Frankot and Chellappa (1988) solve it in closed form: project the slope
field onto the integrable fields in the Fourier domain,

.. math::

    \hat h(\omega) = \frac{\overline{K_x(\omega)}\,\hat p(\omega)
                          + \overline{K_y(\omega)}\,\hat q(\omega)}
                         {|K_x(\omega)|^2 + |K_y(\omega)|^2},
    \qquad \hat h(0) = 0

with :math:`p, q` the slopes along :math:`x` (right) and :math:`y` (down the image) and
:math:`K_x, K_y` the derivative operator's frequency response. The original paper uses
the continuous derivative :math:`i\omega`; bumpkit uses the response of the discrete
kernel that made the map (:mod:`bumpkit.maps.kernels`, ``central`` by default):
:math:`K_x = i\,D(\omega_x) S(\omega_y) / N`, :math:`K_y = i\,D(\omega_y) S(\omega_x) / N`.
That inverts the baker exactly, except at the frequencies the kernel cannot see (where
the denominator vanishes: the mean, and for ``central`` the three Nyquist checkerboards),
which are set to 0.

**Noise damping.** The smoothing kernels' responses fall to 0 towards the Nyquist
frequency, so inverting them exactly multiplies the quantisation noise of an 8-bit map
without bound there. The solve therefore uses

.. math::

    \hat h = (1 + \lambda)\,
        \frac{\overline{K_x}\,\hat p + \overline{K_y}\,\hat q}
             {|K_x|^2 + |K_y|^2 + \lambda\,(\sin^2\omega_x + \sin^2\omega_y)}

(:math:`\lambda` = ``regularization``, default :math:`10^{-3}`): the extra term is the
power of the plain central difference, so ``central`` is still inverted exactly, and the
others are inverted exactly where their response is well above :math:`\sqrt\lambda` of a
central difference's and damped where it is not.

**Maps that do not tile** (``border="clamp"``): the slope field is mirrored into a
:math:`2H \times 2W` field (even reflection of the height, so :math:`p` is odd across
vertical borders and :math:`q` across horizontal ones), which is periodic and free of
the seams a plain FFT would invent; the same solve runs on it and the top-left quarter is
kept. This is the cosine-transform (Neumann boundary) Poisson solution. For the 3x3
kernels with clamp borders it is again an exact inverse; for ``sobel5`` the two outer
texel rows and columns differ slightly (the clamp repeats the edge texel twice, the
mirror does not).

**Round-trip error** on the built-in maps (height -> ``normal_from_height`` -> stored ->
this function, same options; rms after fitting scale and offset, in units of the full
height range; checked by ``tests/maps/test_height_from_normal.py``):

===========  ======  =====================  =====================  ==================
map          border  normals as float32     16-bit PNG             8-bit PNG
===========  ======  =====================  =====================  ==================
planet       wrap    central 2e-5, sobel    central 2e-5, sobel    central 1.4e-3,
                     3e-4, sobel5 1.1e-3    3e-4, sobel5 1.1e-3    sobel5 2.1e-3
planet       clamp   central 1e-8           central 8e-5           central 1.9e-2
bricks       wrap    central 7e-5, sobel    central 7e-5, sobel    central 4.7e-3,
                     1.1e-3, sobel5 7.9e-3  1.1e-3, sobel5 7.9e-3  sobel5 2.0e-2
bricks       clamp   central 4e-8           central 6e-5           central 1.5e-2
===========  ======  =====================  =====================  ==================

With 8-bit maps the clamp (mirrored) solve is worse than the periodic one: a flat texel
stores 128, which decodes to +1/255 rather than 0 (a small constant slope), and the mirror
turns that bias into a sawtooth instead of cancelling it.
"""

from __future__ import annotations

import warnings

import numpy as np

from bumpkit.maps.conventions import check_border, check_y
from bumpkit.maps.gradients import resolve_strength
from bumpkit.maps.kernels import get_kernel

__all__ = [
    "DEFAULT_REGULARIZATION",
    "NormalMapWarning",
    "height_from_normal",
    "not_unit_fraction",
    "rescale_to_unit",
    "slopes_from_normals",
]

#: A vector counts as "not unit length" when its length is off by more than this. (An
#: 8-bit encoded unit normal is off by at most about 0.007.)
UNIT_TOLERANCE = 0.1

#: Warn when more than this fraction of the texels is not unit length or faces away.
WARN_FRACTION = 0.01

# Normals closer to the tangent plane than this are clamped to it: slopes stay finite.
_MIN_NZ = 1e-3

#: The default noise damping: small enough that float maps come back within about 1e-3
#: (rms, in units of the height range) with every kernel, large enough that 8-bit maps
#: made with the smoothing kernels do not blow up.
DEFAULT_REGULARIZATION = 1e-3

# Frequencies where the operator's power is below this (relative to its maximum) are
# treated as invisible to it.
_NULL_POWER = 1e-9


class NormalMapWarning(UserWarning):
    """The input does not look like a normal map (vectors far from unit length)."""


def not_unit_fraction(normal: np.ndarray) -> float:
    r"""The fraction of texels whose vector is not a unit vector facing out.

    A texel counts when :math:`\big|\,\lVert n \rVert - 1\big| > 0.1` or
    :math:`n_z \le 0`.
    """
    xyz = _xyz(normal)
    length = np.sqrt(np.einsum("...i,...i->...", xyz, xyz, dtype=np.float32))
    bad = (np.abs(length - np.float32(1.0)) > UNIT_TOLERANCE) | (xyz[..., 2] <= 0.0)
    return float(np.count_nonzero(bad)) / bad.size


def slopes_from_normals(
    normal: np.ndarray, *, strength: float | None = None, nz: float | None = None, y: str = "up", invert: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    r"""The height slopes :math:`(p, q)` a normal map describes, float32.

    :math:`p = \partial h / \partial x` (right), :math:`q = \partial h / \partial y`
    down the image, in height units per texel, undoing
    :func:`bumpkit.maps.normal_from_height`: :math:`p = -n_x / (s\,n_z)`,
    :math:`q = \pm n_y / (s\,n_z)` (:math:`+` for ``y="up"``), negated when ``invert``.
    :math:`n_z` is clamped to at least 0.001.
    """
    check_y(y)
    s = resolve_strength(strength, nz)
    xyz = _xyz(normal)
    denominator = np.maximum(xyz[..., 2], np.float32(_MIN_NZ)) * np.float32(s)
    sign = np.float32(-1.0 if invert else 1.0)
    p = (-sign) * xyz[..., 0] / denominator
    q = (sign if y == "up" else -sign) * xyz[..., 1] / denominator
    return p.astype(np.float32), q.astype(np.float32)


def height_from_normal(
    normal: np.ndarray,
    *,
    method: str = "central",
    strength: float | None = None,
    nz: float | None = None,
    border: str = "wrap",
    y: str = "up",
    invert: bool = False,
    regularization: float = DEFAULT_REGULARIZATION,
) -> np.ndarray:
    r"""Integrate a normal map back to a height field (Frankot-Chellappa, see module).

    Parameters
    ----------
    normal : (H, W, 3) or (H, W, 4) ndarray of float
        Signed tangent-space normals (decode 8/16-bit maps first with
        :func:`bumpkit.maps.decode_map`); a 4th channel is ignored. At least 2x2.
    method : {"central", "sobel", "scharr", "sobel5"}, keyword-only
        The kernel the map was made with (its spectrum is inverted).
    strength, nz : float, keyword-only
        The slope scale the map was made with (default 51, ggsample09's ``nz = 10``);
        the result is in the height units of that scale.
    border : {"wrap", "clamp"}, keyword-only
        ``"wrap"``: the map tiles (periodic solve); ``"clamp"``: it does not (mirrored
        solve, see module).
    y : {"up", "down"}, keyword-only
        The map's Y convention.
    invert : bool, keyword-only
        The map was made from an inverted height: return the height before inversion
        (up to the offset).
    regularization : float, keyword-only
        :math:`\lambda \ge 0` of the noise damping (see module); 0 inverts the
        kernel exactly, which lets the quantisation noise of an 8-bit map grow
        without bound where a smoothing kernel's response vanishes.

    Returns
    -------
    (H, W) ndarray of float32
        Heights with mean 0 (an integration cannot know the offset), such that
        :func:`bumpkit.maps.normal_from_height` with the same options gives the normals
        back. :func:`rescale_to_unit` maps them onto [0, 1].

    Warns
    -----
    NormalMapWarning
        When over 1 % of the texels are not unit vectors (see
        :func:`not_unit_fraction`); the solve goes on with the vectors' directions.
    """
    kernel = get_kernel(method)
    check_border(border)
    regularization = _check_regularization(regularization)
    resolve_strength(strength, nz)  # refuse a bad scale before any work or warning
    normal = np.asarray(normal)
    if normal.ndim != 3 or normal.shape[2] not in (3, 4) or normal.dtype.kind != "f":
        raise ValueError(f"normal map must be a float (H, W, 3|4) array, got {normal.dtype} {normal.shape}")
    if normal.shape[0] < 2 or normal.shape[1] < 2:
        raise ValueError(f"normal map of {normal.shape[1]}x{normal.shape[0]} texels is too small (at least 2x2)")
    if not np.isfinite(normal[..., :3]).all():
        raise ValueError("normal map contains non-finite values (NaN or infinity)")
    fraction = not_unit_fraction(normal)
    if fraction > WARN_FRACTION:
        warnings.warn(
            f"{fraction:.1%} of the texels are not unit normals facing out: this does not look "
            "like a normal map; integrating their directions anyway",
            NormalMapWarning,
            stacklevel=2,
        )
    p, q = slopes_from_normals(normal, strength=strength, nz=nz, y=y, invert=invert)
    rows, cols = p.shape
    if border == "clamp":
        p = np.block([[p, -p[:, ::-1]], [p[::-1], -p[::-1, ::-1]]])
        q = np.block([[q, q[:, ::-1]], [-q[::-1], -q[::-1, ::-1]]])
    height = _periodic_solve(p, q, kernel, regularization)
    return np.ascontiguousarray(height[:rows, :cols])


def _periodic_solve(p: np.ndarray, q: np.ndarray, kernel, regularization: float) -> np.ndarray:
    rows, cols = p.shape
    wx = 2.0 * np.pi * np.fft.rfftfreq(cols)[np.newaxis, :]
    wy = 2.0 * np.pi * np.fft.fftfreq(rows)[:, np.newaxis]
    # K = i a with a real, so conj(Kx) p + conj(Ky) q = -i (ax p + ay q).
    ax = kernel.derivative_spectrum(wx) * kernel.smoothing_spectrum(wy) / kernel.norm
    ay = kernel.derivative_spectrum(wy) * kernel.smoothing_spectrum(wx) / kernel.norm
    plain = np.sin(wx) ** 2 + np.sin(wy) ** 2  # the central difference's power
    denominator = ax * ax + ay * ay + regularization * plain
    visible = denominator > _NULL_POWER * float(denominator.max())
    factor = np.where(visible, (1.0 + regularization) / np.where(visible, denominator, 1.0), 0.0)
    numerator = ax.astype(np.float32) * np.fft.rfft2(p) + ay.astype(np.float32) * np.fft.rfft2(q)
    spectrum = numerator * (np.complex64(-1j) * factor.astype(np.float32))
    height = np.fft.irfft2(spectrum, s=(rows, cols))
    height -= np.float32(height.mean(dtype=np.float64))
    return height.astype(np.float32, copy=False)


def _check_regularization(value: float) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"regularization must be a number, got {value!r}") from None
    if not (0.0 <= number <= 1.0):
        raise ValueError(f"regularization must lie in [0, 1], got {value!r}")
    return number


def rescale_to_unit(height: np.ndarray) -> np.ndarray:
    r"""Map heights linearly onto [0, 1]: :math:`(h - \min h) / (\max h - \min h)`.

    A flat field becomes all zeros. float32 out.
    """
    height = np.asarray(height, dtype=np.float32)
    lo, hi = float(height.min()), float(height.max())
    if not hi > lo:
        return np.zeros_like(height)
    out = (height - np.float32(lo)) / np.float32(hi - lo)
    return np.clip(out, 0.0, 1.0, out=out)


def _xyz(normal: np.ndarray) -> np.ndarray:
    normal = np.asarray(normal)
    if normal.ndim != 3 or normal.shape[2] < 3:
        raise ValueError(f"normal map must have shape (H, W, 3|4), got {normal.shape}")
    return normal[..., :3].astype(np.float32, copy=False)
