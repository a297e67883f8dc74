r"""Which way up a normal map is, judged from the map alone.

A normal map made from a height field holds its gradient: with the slopes
:math:`p = -n_x / n_z` (along +x, the columns) and :math:`q = -n_y / n_z` (along the
map's +y), the field :math:`(\partial h/\partial x,\ \partial h/\partial r)` over columns
:math:`x` and rows :math:`r` is :math:`(p, -q)` for a +Y-up map and :math:`(p, q)` for a
y-down one. A gradient has no curl, so for the right reading

.. math::

    c_\text{up} = \partial_x(-q) - \partial_r p \approx 0, \qquad
    c_\text{down} = \partial_x q - \partial_r p \approx 0,

while the wrong reading leaves :math:`\pm 2\,\partial_r p`, the cross derivative, which
every relief with slopes in both directions has. The mean squares of the two curls (central
differences, wrap) tell the conventions apart; a map whose slopes run along one axis only
(or that is flat) gives no evidence either way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["YConventionEvidence", "guess_y_convention"]

# one reading must leave this many times less curl than the other to count as evidence
_DECISIVE = 4.0
# below this mean square curl of the worse reading there is nothing to judge
_FLAT = 1e-6


@dataclass(frozen=True)
class YConventionEvidence:
    convention: str | None  # "up", "down" or None (no evidence either way)
    curl_up: float          # mean square curl of the slopes read +Y up
    curl_down: float        # the same read y down

    @property
    def ratio(self) -> float:
        """How many times more curl the rejected reading leaves (1 without evidence)."""
        lo, hi = sorted((self.curl_up, self.curl_down))
        return hi / lo if lo > 0 else (float("inf") if hi > 0 else 1.0)

    def describe(self) -> str:
        """One line on the evidence (a :class:`~bumpkit.i18n.Text`: shown in the user's language)."""
        from bumpkit.i18n import N_, Text

        if self.convention is None:
            return Text(N_("no evidence of its Y convention"))
        other = "down" if self.convention == "up" else "up"
        return Text(N_("its slopes fit a y-{convention} map ({software}) {ratio}x better than a y-{other} one"),
                    convention=self.convention, software="OpenGL, glTF, Blender" if self.convention == "up" else "DirectX",
                    ratio=f"{self.ratio:.0f}", other=other)


def _d(a: np.ndarray, axis: int) -> np.ndarray:
    return (np.roll(a, -1, axis=axis) - np.roll(a, 1, axis=axis)) * 0.5


def guess_y_convention(normal: np.ndarray) -> YConventionEvidence:
    """The Y convention a tangent-space normal map's slopes fit (module docstring).

    ``normal``: (H, W, 3 or 4) signed normals (e.g. decoded from 8 bits), row 0 = top.
    """
    n = np.asarray(normal, dtype=np.float64)
    if n.ndim != 3 or n.shape[2] < 3:
        raise ValueError(f"a normal map must be (H, W, 3 or 4), got shape {n.shape}")
    nz = np.maximum(n[..., 2], 1e-3)  # grazing texels would dominate the sums
    p, q = -n[..., 0] / nz, -n[..., 1] / nz
    dp_rows = _d(p, 0)
    dq_cols = _d(q, 1)
    curl_up = float(np.mean((-dq_cols - dp_rows) ** 2))
    curl_down = float(np.mean((dq_cols - dp_rows) ** 2))
    convention = None
    if max(curl_up, curl_down) > _FLAT:
        if curl_down > _DECISIVE * curl_up:
            convention = "up"
        elif curl_up > _DECISIVE * curl_down:
            convention = "down"
    return YConventionEvidence(convention, curl_up, curl_down)
