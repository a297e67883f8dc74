r"""The derivative kernels of :func:`bumpkit.maps.normal_from_height`, and their spectra.

Every kernel is separable: a derivative :math:`d` along one axis times a smoothing
:math:`s` along the other. With taps indexed :math:`-2 \ldots 2` (:math:`d_{-i} = -d_i`,
:math:`s_{-i} = s_i`) and :math:`h_{r,x}` the height in row :math:`r`, column :math:`x`:

.. math::

    G_x = \frac{1}{N} \sum_j s_j \sum_i d_i\, h_{r+j,\,x+i}, \qquad
    G_y = \frac{1}{N} \sum_j d_j \sum_i s_i\, h_{r+j,\,x+i},
    \qquad N = \Big(\sum_i i\, d_i\Big)\Big(\sum_j s_j\Big)

:math:`G_x` is the derivative towards the right, :math:`G_y` towards the bottom of the
image (increasing rows). :math:`N` makes a ramp :math:`h = a x` give :math:`G_x = a`
exactly, for every kernel. The kernels, :math:`x` across and :math:`y` down::

    central (N = 2)     sobel (N = 8)      scharr (N = 32)     sobel5 (N = 128)
                        -1  0  1           -3  0  3            -1  -2  0  2  1
    -1  0  1            -2  0  2          -10  0 10            -4  -8  0  8  4
                        -1  0  1           -3  0  3            -6 -12  0 12  6
                                                               -4  -8  0  8  4
                                                               -1  -2  0  2  1

(:math:`G_y` uses the transposed kernel.) ``central`` is the lecture's and ggsample09's
difference :math:`h_{x+1} - h_{x-1}`; the others smooth across the derivative, which
suppresses noise and the checkerboard blind spot of central differences. ``sobel5`` is
the 5x5 Sobel: derivative :math:`(-1, -2, 0, 2, 1)` times binomial smoothing
:math:`(1, 4, 6, 4, 1)`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["KERNELS", "METHODS", "GradientKernel", "get_kernel"]


@dataclass(frozen=True)
class GradientKernel:
    """One separable derivative kernel (see the module notes).

    Attributes
    ----------
    name
        The method name used by the API and ``--method``.
    derivative
        :math:`(d_1, d_2)`; :math:`d_0 = 0` and :math:`d_{-i} = -d_i`.
    smoothing
        :math:`(s_0, s_1, s_2)`; :math:`s_{-i} = s_i`.
    """

    name: str
    derivative: tuple[float, float]
    smoothing: tuple[float, float, float]

    @property
    def radius(self) -> int:
        """1 for the 3-tap kernels, 2 for the 5-tap one."""
        return 2 if (self.derivative[1] or self.smoothing[2]) else 1

    @property
    def norm(self) -> float:
        r""":math:`N = (\sum_i i\, d_i)(\sum_j s_j)`: a unit ramp gives a unit derivative."""
        d1, d2 = self.derivative
        s0, s1, s2 = self.smoothing
        return 2.0 * (d1 + 2.0 * d2) * (s0 + 2.0 * s1 + 2.0 * s2)

    @property
    def is_central(self) -> bool:
        """True for the plain central difference (no smoothing)."""
        return self.radius == 1 and self.smoothing[1] == 0.0

    def derivative_spectrum(self, omega: np.ndarray) -> np.ndarray:
        r"""The derivative taps' frequency response, divided by :math:`i`:
        :math:`2 (d_1 \sin\omega + d_2 \sin 2\omega)` (a shift :math:`h_{x+1}` is
        :math:`e^{i\omega}` in numpy's FFT convention)."""
        d1, d2 = self.derivative
        return 2.0 * (d1 * np.sin(omega) + d2 * np.sin(2.0 * omega))

    def smoothing_spectrum(self, omega: np.ndarray) -> np.ndarray:
        r""":math:`s_0 + 2 s_1 \cos\omega + 2 s_2 \cos 2\omega`."""
        s0, s1, s2 = self.smoothing
        return s0 + 2.0 * s1 * np.cos(omega) + 2.0 * s2 * np.cos(2.0 * omega)


KERNELS: dict[str, GradientKernel] = {
    kernel.name: kernel
    for kernel in (
        GradientKernel("central", (1.0, 0.0), (1.0, 0.0, 0.0)),
        GradientKernel("sobel", (1.0, 0.0), (2.0, 1.0, 0.0)),
        GradientKernel("scharr", (1.0, 0.0), (10.0, 3.0, 0.0)),
        GradientKernel("sobel5", (2.0, 1.0), (6.0, 4.0, 1.0)),
    )
}

#: The method names, in the order the CLI lists them.
METHODS = tuple(KERNELS)


def get_kernel(method: str) -> GradientKernel:
    """The kernel called ``method``, or ValueError naming the choices."""
    try:
        return KERNELS[method]
    except (KeyError, TypeError):
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}") from None
