"""The uniforms of glTF's material-extension layers (``shaders/common/pbr_layers.glsl``):
one :class:`Parameter` per factor, each the uniform of its name, grouped by the define that
declares it (docs/reference/lighting.md#material-extensions). A material's values come
from its :class:`~bumpkit.mesh.material_layers.MaterialLayers` (:func:`layer_values`)."""

from __future__ import annotations

import math

from bumpkit.mesh.material_layers import DEFAULT_IOR, MaterialLayers
from bumpkit.techniques.classic_bump import TEXTURE_SCALE_LIMIT
from bumpkit.techniques.model import Parameter

_LARGE = 65504.0  # the largest half float: a bound for factors the extensions leave open

LAYER_PARAMETERS: dict[str, tuple[Parameter, ...]] = {
    "MATERIAL_SPECULAR": (
        Parameter("ior", DEFAULT_IOR, 0.0, 10.0,
                  "KHR_materials_ior: the index of refraction, F0 = ((ior - 1) / (ior + 1))^2 (0: F0 = 1, no refraction)"),
        Parameter("specular_weight", 1.0, 0.0, 1.0, "KHR_materials_specular: the weight of the dielectric's Fresnel term"),
        Parameter("specular_color_factor", (1.0, 1.0, 1.0), 0.0, _LARGE,
                  "KHR_materials_specular: the dielectric's F0 colour, F0 = min(F0(ior) colour, 1)", components=3),
    ),
    "MATERIAL_CLEARCOAT": (
        Parameter("clearcoat_factor", 0.0, 0.0, 1.0, "KHR_materials_clearcoat: the coat's weight"),
        Parameter("clearcoat_roughness_factor", 0.0, 0.0, 1.0, "KHR_materials_clearcoat: the coat's perceptual roughness"),
    ),
    "MATERIAL_SHEEN": (
        Parameter("sheen_color_factor", (0.0, 0.0, 0.0), 0.0, 1.0, "KHR_materials_sheen: the sheen's colour",
                  components=3),
        Parameter("sheen_roughness_factor", 0.0, 0.0, 1.0, "KHR_materials_sheen: the fibres' roughness"),
    ),
    "MATERIAL_TRANSMISSION": (
        Parameter("transmission_factor", 0.0, 0.0, 1.0,
                  "KHR_materials_transmission: the share of the diffuse lobe light passes through"),
    ),
    "MATERIAL_VOLUME": (
        Parameter("thickness_factor", 0.0, 0.0, _LARGE, "KHR_materials_volume: the volume's thickness (model units)"),
        Parameter("attenuation_distance", _LARGE, 1e-6, _LARGE,
                  "KHR_materials_volume: the distance light travels to reach attenuation_color"),
        Parameter("attenuation_color", (1.0, 1.0, 1.0), 0.0, 1.0,
                  "KHR_materials_volume: the colour white light becomes over attenuation_distance", components=3),
    ),
}
"""The parameters each layer's define declares, in the order ``pbr_layers.glsl`` declares them."""

_FIELD_OF = {"ior": "ior", "specular_weight": "specular", "specular_color_factor": "specular_color",
             "clearcoat_factor": "clearcoat", "clearcoat_roughness_factor": "clearcoat_roughness",
             "sheen_color_factor": "sheen_color", "sheen_roughness_factor": "sheen_roughness",
             "transmission_factor": "transmission", "thickness_factor": "thickness",
             "attenuation_distance": "attenuation_distance", "attenuation_color": "attenuation_color"}
"""Each uniform's :class:`MaterialLayers` field."""


LAYER_MAPS: dict[str, tuple[str, tuple[str, ...]]] = {
    "MATERIAL_SPECULAR_MAP": ("MATERIAL_SPECULAR", ("specular_color_texture", "specular_weight_texture")),
    "MATERIAL_CLEARCOAT_MAP": ("MATERIAL_CLEARCOAT", ("clearcoat_texture", "clearcoat_roughness_texture")),
    "MATERIAL_CLEARCOAT_NORMAL_MAP": ("MATERIAL_CLEARCOAT", ("clearcoat_normal_texture",)),
    "MATERIAL_SHEEN_MAP": ("MATERIAL_SHEEN", ("sheen_color_texture", "sheen_roughness_texture")),
    "MATERIAL_TRANSMISSION_MAP": ("MATERIAL_TRANSMISSION", ("transmission_texture",)),
    "MATERIAL_VOLUME_MAP": ("MATERIAL_VOLUME", ("thickness_texture",)),
}
"""The defines of the layers' textures (``shaders/common/pbr_layer_inputs.glsl``): each the
layer whose factors its texture multiplies and the :class:`~bumpkit.mesh.model.MaterialDesc`
fields that set it (the packed maps' channels: bumpkit.scenes.layer_maps)."""

CLEARCOAT_NORMAL_SCALE = Parameter("clearcoat_normal_scale", 1.0, -TEXTURE_SCALE_LIMIT, TEXTURE_SCALE_LIMIT,
                                   "KHR_materials_clearcoat: clearcoatNormalTexture.scale, the coat normal's x and y")
"""The coat normal texture's scale, a uniform of ``MATERIAL_CLEARCOAT_NORMAL_MAP`` (a texture
info's property, not a layer factor: :class:`~bumpkit.mesh.model.MaterialDesc` holds it)."""


def layer_map_values(material, features: tuple[str, ...]) -> dict[str, float]:
    """The uniforms of the layers' textures the material draws (``features``: its defines):
    the coat normal's scale."""
    if "MATERIAL_CLEARCOAT_NORMAL_MAP" not in features:
        return {}
    return {CLEARCOAT_NORMAL_SCALE.name: float(material.clearcoat_normal_scale)}


def material_layer_features(material) -> tuple[str, ...]:
    """The layer defines of a material: its layers' (:meth:`MaterialLayers.features`), the
    specular layer's where only its textures differ from the default (factor 1, white), then
    the defines of the textures it has for them (:data:`LAYER_MAPS`)."""
    layers = material.layers.features()
    if "MATERIAL_SPECULAR" not in layers and _has(material, LAYER_MAPS["MATERIAL_SPECULAR_MAP"][1]):
        layers = ("MATERIAL_SPECULAR", *layers)
    return layers + tuple(define for define, (layer, names) in LAYER_MAPS.items()
                          if layer in layers and _has(material, names))


def _has(material, names) -> bool:
    """True where the material has one of these textures."""
    return any(getattr(material, name, None) is not None for name in names)


def layer_parameters(layers: MaterialLayers, features: tuple[str, ...] | None = None) -> tuple[Parameter, ...]:
    """The parameters of the layers this material has (``features``: its defines, by
    default its layers')."""
    features = layers.features() if features is None else features
    return tuple(p for feature in features if feature in LAYER_PARAMETERS for p in LAYER_PARAMETERS[feature])


def _as_uniform(parameter: Parameter, value: float) -> float:
    """``value``, infinity (a clear volume's distance) as the parameter's maximum; a finite
    value outside the range is moved, and said, by bumpkit.scenes.file_values."""
    if not math.isfinite(value):
        return parameter.maximum
    return float(value)


def layer_values(layers: MaterialLayers, features: tuple[str, ...] | None = None) -> dict[str, object]:
    """The uniforms' values for the layers this material has (``features`` as
    :func:`layer_parameters` takes them; an infinite attenuation distance is the largest
    half float: clear for any thickness)."""
    out: dict[str, object] = {}
    for p in layer_parameters(layers, features):
        value = getattr(layers, _FIELD_OF[p.name])
        out[p.name] = tuple(_as_uniform(p, v) for v in value) if p.components > 1 else _as_uniform(p, value)
    return out
