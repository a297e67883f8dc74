"""glTF's material extensions onto a :class:`~bumpkit.mesh.model.MaterialDesc`: the layers
of ``KHR_materials_ior``, ``_specular``, ``_clearcoat``, ``_sheen``, ``_transmission`` and
``_volume`` (:class:`~bumpkit.mesh.material_layers.MaterialLayers`), and
``KHR_materials_pbrSpecularGlossiness`` converted to the metallic-roughness terms it implies.

Specular-glossiness (diffuse ``d``, specular ``s``, glossiness ``g``) is drawn as the
Khronos sample viewer lights it, which the metallic-roughness core with
KHR_materials_specular's F0 holds exactly:

.. math::
    c = d\\,(1 - \\max(s_r, s_g, s_b)),\\quad m = 0,\\quad r = 1 - g,\\quad F_0 = s

(F0 as the specular colour ``s / 0.04`` at ior 1.5). The factors are read here; the
layers' textures are read by the importer through their map kinds (``layer`` and
``layer_color`` in :mod:`bumpkit.map_kinds`, packed into the layers of two texture arrays
as :data:`~bumpkit.map_kinds.TEXTURE_UNITS` says), the coat normal texture's ``scale``
here (:attr:`~bumpkit.mesh.model.MaterialDesc.clearcoat_normal_scale`).
The diffuse texture is the base colour texture; the specular-glossiness texture is
converted texel by texel (:mod:`bumpkit.mesh.specular_glossiness`).
"""

from __future__ import annotations

import math
from dataclasses import replace

from bumpkit.i18n import N_, Text
from bumpkit.mesh.material_layers import DEFAULT_IOR, MaterialLayers, f0_from_ior

SPECULAR_GLOSSINESS = "KHR_materials_pbrSpecularGlossiness"

LAYER_EXTENSIONS: dict[str, dict[str, tuple[str, int, float, float]]] = {
    "KHR_materials_ior": {"ior": ("ior", 1, 1.0, math.inf)},
    "KHR_materials_specular": {"specularFactor": ("specular", 1, 0.0, 1.0),
                               "specularColorFactor": ("specular_color", 3, 0.0, math.inf)},
    "KHR_materials_clearcoat": {"clearcoatFactor": ("clearcoat", 1, 0.0, 1.0),
                                "clearcoatRoughnessFactor": ("clearcoat_roughness", 1, 0.0, 1.0)},
    "KHR_materials_sheen": {"sheenColorFactor": ("sheen_color", 3, 0.0, 1.0),
                            "sheenRoughnessFactor": ("sheen_roughness", 1, 0.0, 1.0)},
    "KHR_materials_transmission": {"transmissionFactor": ("transmission", 1, 0.0, 1.0)},
    "KHR_materials_volume": {"thicknessFactor": ("thickness", 1, 0.0, math.inf),
                             "attenuationDistance": ("attenuation_distance", 1, 0.0, math.inf),
                             "attenuationColor": ("attenuation_color", 3, 0.0, 1.0)},
}
"""Each layer extension's properties: (MaterialLayers field, components, minimum, maximum)."""

ALSO_ALLOWED: dict[str, dict[str, tuple[float, ...]]] = {"KHR_materials_ior": {"ior": (0.0,)}}
"""The values an extension's schema allows outside its property's range: KHR_materials_ior's
0 (``oneOf`` exactly 0 or at least 1), whose Fresnel term is 1, ((0 - 1) / (0 + 1))^2."""

DRAWN_EXTENSIONS = frozenset({*LAYER_EXTENSIONS, SPECULAR_GLOSSINESS})
"""The material extensions this module draws (bumpkit.mesh.gltf adds them to the supported ones)."""


def _number(value, components: int, low: float, high: float):
    """The property as a float or a tuple of ``components`` floats in [low, high], or None."""
    items = value if components > 1 else [value]
    if not isinstance(items, (list, tuple)) or len(items) != components:
        return None
    try:
        numbers = [float(v) for v in items]
    except (TypeError, ValueError):
        return None
    if not all(low <= v <= high or (v == math.inf and high == math.inf) for v in numbers):
        return None
    return tuple(numbers) if components > 1 else numbers[0]


def _read(extension, name: str, prop: str, spec: tuple[str, int, float, float], error):
    _, components, low, high = spec
    if components == 1 and _number(extension[prop], 1, -math.inf, math.inf) in ALSO_ALLOWED.get(name, {}).get(prop, ()):
        return float(extension[prop])
    value = _number(extension[prop], components, low, high)
    if value is None:
        span = Text(N_("{count} numbers"), count=components) if components > 1 else Text(N_("a number"))
        raise error(Text(N_("{property} must be {span} in {low}..{high}"), property=f"{name}.{prop}", span=span,
                         low=f"{low:g}", high=f"{high:g}"))
    return value


def _textures_named(extension: dict) -> list[str]:
    return sorted(k for k, v in extension.items() if k.endswith("Texture") and isinstance(v, dict))


def _read_slots() -> frozenset[str]:
    """The extensions' texture slots the importer reads through the map kinds (``EXTENSION/slot``)."""
    from bumpkit.map_kinds import gltf_texture_slots

    return frozenset(slot for _, _, slot in gltf_texture_slots() if "/" in slot)


def apply_material_extensions(material, extensions: dict | None, *, where: str, error, texture, notes: list[str]):
    """``material`` with its extensions' layers and, for specular-glossiness, the converted
    factors. ``error(text)`` makes the loader's InputError for a bad value (``where``: the
    material), ``texture(info, slot)`` reads a texture info as the loader does; textures
    that are not read are named in one note per material."""
    extensions = extensions or {}
    fields: dict[str, object] = {}
    unread: list[str] = []
    for name, properties in LAYER_EXTENSIONS.items():
        extension = extensions.get(name)
        if not isinstance(extension, dict):
            continue
        for prop, spec in properties.items():
            if prop in extension:
                fields[spec[0]] = _read(extension, name, prop, spec,
                                        lambda text: error(Text(N_("{path}: {error}"), path=where, error=text)))
        unread += [f"{name}.{t}" for t in _textures_named(extension) if f"{name}/{t}" not in _read_slots()]
    out = material
    coat_normal = (extensions.get("KHR_materials_clearcoat") or {}).get("clearcoatNormalTexture")
    if isinstance(coat_normal, dict) and "scale" in coat_normal:
        out = replace(out, clearcoat_normal_scale=_read(
            coat_normal, "KHR_materials_clearcoat.clearcoatNormalTexture", "scale", ("", 1, -math.inf, math.inf),
            lambda text: error(f"{where}: {text}")))
    glossy = extensions.get(SPECULAR_GLOSSINESS)
    if isinstance(glossy, dict):
        out, fields = _specular_glossiness(out, glossy, fields, where, error, texture)
        unread += [f"{SPECULAR_GLOSSINESS}.{t}" for t in _textures_named(glossy)
                   if t not in ("diffuseTexture", "specularGlossinessTexture")]
    if unread:
        notes.append(Text(N_("{where}: the extensions' textures {names} are not read (their factors are)"), where=where, names=', '.join(unread)))
    return replace(out, layers=MaterialLayers(**fields)) if fields else out


def _specular_glossiness(material, glossy: dict, fields: dict, where: str, error, texture):
    """The conversion of the module docstring; ``fields``: the layers so far, with the specular colour."""
    def get(prop, components, default):
        if prop not in glossy:
            return default
        value = _number(glossy[prop], components, 0.0, 1.0)
        if value is None:
            span = Text(N_("{count} numbers"), count=components) if components > 1 else Text(N_("a number"))
            raise error(Text(N_("{where}: {property} must be {span} in {low}..{high}"), where=where,
                             property=f"{SPECULAR_GLOSSINESS}.{prop}", span=span, low="0", high="1"))
        return value

    diffuse = get("diffuseFactor", 4, (1.0, 1.0, 1.0, 1.0))
    specular = get("specularFactor", 3, (1.0, 1.0, 1.0))
    glossiness = get("glossinessFactor", 1, 1.0)
    keep = 1.0 - max(specular)
    base = (*(c * keep for c in diffuse[:3]), diffuse[3])
    f0 = f0_from_ior(DEFAULT_IOR)
    fields = {**fields, "ior": DEFAULT_IOR, "specular": 1.0, "specular_color": tuple(s / f0 for s in specular)}
    changed = dict(base_color=base, metallic=0.0, roughness=1.0 - glossiness)
    diffuse_texture = None
    if isinstance(glossy.get("diffuseTexture"), dict):
        diffuse_texture = texture(TextureInfo(glossy["diffuseTexture"]), "diffuseTexture")
    glossy_texture = None
    if isinstance(glossy.get("specularGlossinessTexture"), dict):
        glossy_texture = texture(TextureInfo(glossy["specularGlossinessTexture"]), "specularGlossinessTexture")
    if glossy_texture is not None:  # the conversion per texel: into the base colour, roughness and F0 textures
        from bumpkit.mesh.specular_glossiness import converted_textures

        diffuse_texture, roughness_texture = converted_textures(diffuse_texture, glossy_texture, specular, glossiness)
        changed.update(base_color=tuple(diffuse), roughness=1.0, metallic_roughness_texture=roughness_texture,
                       specular_color_texture=glossy_texture)
    if diffuse_texture is not None:
        has_alpha = diffuse_texture.image.shape[2] in (2, 4)
        changed.update(base_color_texture=diffuse_texture, alpha_texture=diffuse_texture if has_alpha else None)
    return replace(material, **changed), fields


class TextureInfo:
    """A texture info of an extension (JSON) with the attributes the loader's reader uses."""

    def __init__(self, info: dict):
        self.index = info.get("index")
        self.texCoord = info.get("texCoord")
        self.extensions = info.get("extensions")


def extension_texture_info(extensions: dict | None, slot: str) -> TextureInfo | None:
    """The texture info of a map kind's ``EXTENSION/slot`` in a material's extensions, or None."""
    extension, name = slot.split("/")
    info = ((extensions or {}).get(extension) or {}).get(name)
    return TextureInfo(info) if isinstance(info, dict) else None
