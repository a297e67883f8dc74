"""Where a technique puts a height: the parameters that place a height h at an elevation,
and the height that lies on the polygon, which a map set without heights is drawn at."""

from __future__ import annotations

HEIGHT_PLACEMENTS = (("height_scale", "height_bias"), ("displacement_scale", "displacement_bias"))
"""The (scale, bias) pairs that place a height h at the elevation ``scale * h + bias``:
the parallax family's (in texture units) and displacement's (object units)."""


def flush_height(technique, params) -> float:
    r"""The height :math:`h` that lies on the polygon for ``technique`` with ``params``:
    :math:`s h + b = 0`, i.e. :math:`h = -b / s` clamped to [0, 1] (1 for the parallax
    family's default bias :math:`-s`, 0 for displacement's 0); 1 where the height is a
    depth below the polygon without a bias (LearnOpenGL's depth 1 - h); 0 for a technique
    that places no height (the bump family takes only slopes, which a flat field has none of)."""
    defaults = {p.name: p.default for p in technique.all_parameters()}
    for scale_name, bias_name in HEIGHT_PLACEMENTS:
        if scale_name in defaults and bias_name in defaults:
            scale = float(params.get(scale_name, defaults[scale_name]))
            bias = float(params.get(bias_name, defaults[bias_name]))
            return min(1.0, max(0.0, -bias / scale)) if scale > 0 else 0.0
    return 1.0 if "height_scale" in defaults else 0.0
