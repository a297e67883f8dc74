"""Explain mode (``bumpkit explain``, the viewer's explain panel): what a technique computed
at one pixel, read back from the GPU through the technique's own program with
``output=explain`` (``shaders/chunks/debug_explain.frag.glsl``), never recomputed:

* the shading: tangent frame, light / view / half vectors in eye and tangent space, the
  normal-map texel and its decode, the Blinn-Phong terms (:mod:`~bumpkit.explain.shading`);
* for the parallax family, the march: each sample down the view ray and along the shadow
  ray, the hit, and the true intersection from the ray tracer (:mod:`~bumpkit.explain.march`);
* per-frame maps: lookups, texture fetches and hit error per pixel
  (:mod:`~bumpkit.explain.frame_maps`);
* figures of all three drawn with Pillow, and the numbers as JSON (:mod:`~bumpkit.explain.report`).
"""

from bumpkit.explain.probe import Probe, explainable_names
from bumpkit.explain.report import Report, explain, explain_pixel, figures, write_report

__all__ = ["Probe", "Report", "explain", "explain_pixel", "explainable_names", "figures", "write_report"]
