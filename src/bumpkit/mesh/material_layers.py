"""The layers glTF's material extensions put on the metallic-roughness BRDF, as data
(docs/reference/lighting.md#material-extensions): what ``KHR_materials_ior``,
``_specular``, ``_clearcoat``, ``_sheen``, ``_transmission`` and ``_volume`` hold, with
the extensions' defaults, so that a material without them has the default record and is
drawn as before (each layer is a define only where it differs: :meth:`features`).

The dielectric's reflectance at normal incidence follows from the index of refraction
and KHR_materials_specular's colour (the extensions' formula):

.. math::
    F_0 = \\min\\left(\\left(\\frac{ior - 1}{ior + 1}\\right)^2 specularColor,\\ 1\\right)

and ``specular`` (KHR_materials_specular's factor) weighs the dielectric's Fresnel term:
``f = c_diff (1 - w F) / pi + w F D Vis``. Volume: Beer-Lambert attenuation over the
thickness ``d``, ``T = attenuationColor ^ (d / attenuationDistance)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

RGB = tuple[float, float, float]

DEFAULT_IOR = 1.5
"""glTF's index of refraction (F0 = 0.04), KHR_materials_ior's default."""


def f0_from_ior(ior: float) -> float:
    """``((ior - 1) / (ior + 1))²``: the reflectance at normal incidence of a dielectric
    in air (ior 1.5: 0.04; ior 1: 0)."""
    return ((ior - 1.0) / (ior + 1.0)) ** 2


@dataclass(frozen=True)
class MaterialLayers:
    """A material's extension layers; the defaults are the extensions' own (nothing added).

    ``ior``, ``specular`` (factor), ``specular_color``: the dielectric's Fresnel
    (module docstring). ``clearcoat``, ``clearcoat_roughness``: a coat of ior 1.5 over the
    material. ``sheen_color``, ``sheen_roughness``: the Charlie fibre sheen (black: none).
    ``transmission``: the share of the diffuse lobe that light passes through;
    ``thickness``, ``attenuation_distance`` (inf: clear), ``attenuation_color``: the volume
    behind the surface."""

    ior: float = DEFAULT_IOR
    specular: float = 1.0
    specular_color: RGB = (1.0, 1.0, 1.0)
    clearcoat: float = 0.0
    clearcoat_roughness: float = 0.0
    sheen_color: RGB = (0.0, 0.0, 0.0)
    sheen_roughness: float = 0.0
    transmission: float = 0.0
    thickness: float = 0.0
    attenuation_distance: float = math.inf
    attenuation_color: RGB = (1.0, 1.0, 1.0)

    @property
    def dielectric_f0(self) -> RGB:
        """F0 of the dielectric, per channel (module docstring), before the weight ``specular``."""
        f0 = f0_from_ior(self.ior)
        return tuple(min(f0 * c, 1.0) for c in self.specular_color)  # type: ignore[return-value]

    def differs(self, *names: str) -> bool:
        """True when any of these fields is not its default."""
        defaults = MaterialLayers()
        return any(getattr(self, n) != getattr(defaults, n) for n in names)

    def features(self) -> tuple[str, ...]:
        """The defines of the layers this material has (``shaders/common/pbr_layers.glsl``)."""
        out = []
        if self.differs("ior", "specular", "specular_color"):
            out.append("MATERIAL_SPECULAR")
        if self.clearcoat > 0.0:
            out.append("MATERIAL_CLEARCOAT")
        if any(self.sheen_color):
            out.append("MATERIAL_SHEEN")
        if self.transmission > 0.0:
            out.append("MATERIAL_TRANSMISSION")
            if self.thickness > 0.0:  # a volume: refracted, and attenuated where its colour says
                out.append("MATERIAL_VOLUME")
        return tuple(out)


LAYER_FIELDS = tuple(f.name for f in fields(MaterialLayers))

