"""The technique atlas: every surface-detail technique next to the ground truth (the
height field as a finely tessellated, truly displaced mesh), on a plane and on the
sphere at three view angles, with PSNR, SSIM, cost and texture fetches; written as a
contact sheet, a quality-against-cost chart, an HTML page and JSON (``bumpkit atlas``).

:mod:`~bumpkit.atlas.scenes` says what is drawn, :mod:`~bumpkit.atlas.entries` which
techniques and with which parameters, :mod:`~bumpkit.atlas.build` how the truth is made
and what is measured, :mod:`~bumpkit.atlas.metrics` the measures, and
:mod:`~bumpkit.atlas.output` the files.
"""

from bumpkit.atlas.build import Atlas, AtlasOptions, build_atlas, pareto_front
from bumpkit.atlas.entries import ENTRIES, Entry, select, skipped
from bumpkit.atlas.metrics import compare, psnr_from_mse, rmse, ssim
from bumpkit.atlas.output import FILES, write_atlas
from bumpkit.atlas.scenes import ANGLES, SceneSet, Surface, surface, views
from bumpkit.atlas.schema import load_schema, validate

__all__ = [
    "ANGLES", "Atlas", "AtlasOptions", "ENTRIES", "Entry", "FILES", "SceneSet", "Surface", "build_atlas", "compare",
    "load_schema", "pareto_front", "psnr_from_mse", "rmse", "select", "skipped", "ssim", "surface", "validate", "views",
    "write_atlas",
]
