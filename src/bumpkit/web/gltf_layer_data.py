"""What the playground reads a glTF material's extension layers with (``pages/gltf_draw.js``'s
``materialLayers``), from the Python rules ``bumpkit render`` reads and draws them with
(:mod:`bumpkit.mesh.gltf_material_extensions`, :mod:`bumpkit.techniques.material_layers`):
part of ``gltf/materials.json`` (:mod:`bumpkit.web.gltf_programs`)."""

from __future__ import annotations

import numpy as np


def _layer_fields() -> dict[str, str]:
    """Each layer uniform's :class:`~bumpkit.mesh.material_layers.MaterialLayers` field,
    learnt: the uniform :func:`~bumpkit.techniques.material_layers.layer_values` changes
    when that field alone changes (every layer on)."""
    from dataclasses import fields, replace

    from bumpkit.mesh.material_layers import MaterialLayers
    from bumpkit.techniques.material_layers import layer_values

    every = MaterialLayers(ior=1.4, specular=0.9, specular_color=(0.9, 0.8, 0.7), clearcoat=0.5, clearcoat_roughness=0.3,
                           sheen_color=(0.5, 0.4, 0.3), sheen_roughness=0.2, transmission=0.5, thickness=1.0,
                           attenuation_distance=2.0, attenuation_color=(0.6, 0.5, 0.4))
    base, out = layer_values(every), {}
    for f in fields(MaterialLayers):
        value = getattr(every, f.name)
        changed = layer_values(replace(every, **{f.name: tuple(v * 0.5 for v in value) if isinstance(value, tuple)
                                                 else value * 0.5 + (0.25 if f.name == "ior" else 0.0)}))
        moved = [name for name in base if changed[name] != base[name]]
        if len(moved) != 1:
            raise ValueError(f"MaterialLayers.{f.name} moves the uniforms {moved}, not one")
        out[moved[0]] = f.name
    return out


def layer_data() -> dict:
    """What the page reads a material's extension layers with: each extension's properties
    (``extensions``: MaterialLayers field, components, range, an open end null, and the
    values the schema allows outside it), the
    layers' defaults (``defaults``; a clear volume's infinite distance null), and each
    layer define's uniforms (``uniforms``: name, field, range, components) whose ranges
    :func:`~bumpkit.scenes.file_values.within_ranges` draws a file's values within, the 2D arrays the
    extensions' textures are packed into (``packed``: :func:`packed_layout`), and the coat
    normal texture's scale uniform (``coat_normal_scale``)."""
    from dataclasses import asdict

    from bumpkit.mesh.gltf_material_extensions import ALSO_ALLOWED, LAYER_EXTENSIONS
    from bumpkit.mesh.material_layers import MaterialLayers
    from bumpkit.techniques.material_layers import CLEARCOAT_NORMAL_SCALE, LAYER_PARAMETERS

    def finite(value):
        if isinstance(value, (tuple, list)):
            return [finite(v) for v in value]
        return value if np.isfinite(value) else None

    field_of = _layer_fields()
    return {"extensions": {name: {prop: [field, n, finite(low), finite(high), list(ALSO_ALLOWED.get(name, {}).get(prop, ()))]
                                  for prop, (field, n, low, high) in props.items()}
                           for name, props in LAYER_EXTENSIONS.items()},
            "defaults": {k: finite(v) for k, v in asdict(MaterialLayers()).items()},
            "uniforms": {define: [[p.name, field_of[p.name], p.minimum, p.maximum, p.components] for p in parameters]
                         for define, parameters in LAYER_PARAMETERS.items()},
            "packed": packed_layout(),
            "coat_normal_scale": {"name": CLEARCOAT_NORMAL_SCALE.name, "define": "MATERIAL_CLEARCOAT_NORMAL_MAP",
                                  "low": CLEARCOAT_NORMAL_SCALE.minimum, "high": CLEARCOAT_NORMAL_SCALE.maximum,
                                  "field": "clearcoat_normal_texture"}}


def packed_layout() -> list[dict]:
    """The packed kinds' records (:attr:`bumpkit.map_kinds.MapKind.layers`) as the page packs
    them (``pages/gltf_layers.js``, as :func:`bumpkit.scenes.layer_maps.layer_maps` does):
    each kind's sampler, its material fields in order (the first the material has gives the
    sampler and coordinates), the glTF slot of each field, its sRGB colour fields, and each
    layer's fill and sources (field, the texture's channels, the layer's)."""
    from bumpkit.map_kinds import gltf_texture_slots
    from bumpkit.scenes.layer_maps import PACKED_KINDS

    slots = {field: slot for _, field, slot in gltf_texture_slots()}
    return [{"sampler": kind.sampler, "fields": list(kind.material_fields),
             "slots": {field: slots[field] for field in kind.material_fields},
             "colour_fields": [f for f in kind.material_fields if kind.is_colour(f)],
             "layers": [{"name": layer.name, "fill": list(layer.fill), "sources": [list(s) for s in layer.sources]}
                        for layer in kind.layers]} for kind in PACKED_KINDS.values()]


def specular_glossiness_data() -> dict:
    """What ``pages/gltf_specgloss.js`` converts KHR_materials_pbrSpecularGlossiness with
    (:mod:`bumpkit.mesh.gltf_material_extensions`' numbers): the extension's name, the ior
    and F0 its specular colour is relative to, and the slot the specular colour texture is
    read from (the converted material's: the specular-glossiness texture itself)."""
    from bumpkit.map_kinds import gltf_texture_slots
    from bumpkit.mesh.gltf_material_extensions import SPECULAR_GLOSSINESS
    from bumpkit.mesh.material_layers import DEFAULT_IOR, f0_from_ior

    slot = next(slot for _, field, slot in gltf_texture_slots() if field == "specular_color_texture")
    return {"extension": SPECULAR_GLOSSINESS, "ior": DEFAULT_IOR, "f0": f0_from_ior(DEFAULT_IOR), "specular_slot": slot}
