"""Every material map kind (bumpkit.map_kinds.MAP_KINDS) as the renderer reads it: a map
set brings it in its SurfaceMaps field, the texture holds the map's samples, and its
stand-in leaves the picture as a map of the stand-in's texel would (so that a missing map
is the map that changes nothing)."""

from __future__ import annotations

import dataclasses
from dataclasses import replace

import numpy as np
import pytest

from bumpkit.map_kinds import MAP_KINDS, MATERIAL_KINDS, MapKind
from bumpkit.mesh.model import MaterialDesc, TextureRef
from bumpkit.render import Scene, SurfaceMaps
from bumpkit.scenes.model_scene import material_maps, material_params, material_technique

from .quad_scene import constant_maps, quad

ALBEDO = (0.8, 0.45, 0.2, 1.0)
STANDING_IN = [k for k in MATERIAL_KINDS if k.stand_in is not None]


def test_every_material_kind_is_a_surface_maps_field_and_every_map_field_a_kind():
    fields = {f.name for f in dataclasses.fields(SurfaceMaps)}
    arrays = {"color", "height", "specular", "gloss", "decal", "normal", "metallic_roughness", "emission", "occlusion",
              "layer", "layer_color"}
    assert {k.field for k in MATERIAL_KINDS} == arrays
    assert arrays <= fields
    assert "extra" in fields  # a kind added later brings its maps there (SurfaceMaps.array)
    for kind in MAP_KINDS.values():
        if kind.colour_space == "srgb":  # the map set says whether it holds linear data
            assert f"{kind.field}_srgb" in fields, kind.name
    assert all(k.stand_in is not None or k.builder is not None for k in MATERIAL_KINDS)


def _sample_array(kind, rng):
    """A 4 x 4 map of this kind's shape and sample type, not constant (a 2D array's: each layer)."""
    channels = len(kind.stand_in) if kind.stand_in else 4
    shape = (len(kind.layers),) * bool(kind.layers) + ((4, 4) if channels == 1 else (4, 4, channels))
    if kind.stand_in_dtype == "uint8":
        return rng.integers(0, 256, shape).astype(np.uint8)
    return rng.integers(0, 256, shape).astype(np.float32) / np.float32(255.0)


@pytest.mark.parametrize("kind", STANDING_IN, ids=lambda k: k.name)
def test_a_kinds_texture_holds_the_maps_samples_and_its_stand_ins_texel(renderer, kind):
    rng = np.random.default_rng(kind.unit)
    array = _sample_array(kind, rng)
    for given, expected in ((array, array), (None, kind.stand_in_array())):
        maps = constant_maps(ALBEDO, 0.5, **{kind.field: given})
        tex = renderer.textures_for(maps, nz=0.5, normal_format="rgba8").get(kind.sampler)
        dtype = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}[tex.dtype]
        want = expected if expected.ndim >= 3 else expected[..., None]  # a 2D array's layers first
        texels = np.frombuffer(tex.read(), dtype).reshape(want.shape[:-1] + (tex.components,))
        if tex.dtype == "f1" and want.dtype != np.uint8:
            want = np.round(want * 255.0)
        np.testing.assert_array_equal(texels, want.astype(dtype), err_msg=kind.name)
        renderer.release_textures(maps)


def _classic(technique, **params):
    def draw(renderer, kind, array):
        scene = Scene(mesh=quad(), maps=constant_maps(ALBEDO, 0.0, **{kind.field: array}), light_eye=(0.5, 0.4, 1.0))
        return np.asarray(renderer.render(scene, technique, 0.0, params))
    return draw


def _gltf(renderer, kind, array):
    tex = TextureRef(image=np.full((2, 2, 4), 0.6, np.float32), source="test", srgb=False)
    material = MaterialDesc(name="glow", lighting="pbr", metallic=0.5, roughness=0.5, emissive=(1.0, 0.5, 0.25),
                            metallic_roughness_texture=tex, occlusion_texture=tex, emissive_texture=tex)
    maps = replace(material_maps(material), **{kind.field: array})
    scene = Scene(mesh=quad(), maps=maps, light_eye=(0.0, 0.0, 1.0))
    return np.asarray(renderer.render(scene, material_technique(material), 0.0, material_params(material)))


def _layered(**textures):
    """A glTF material with layer textures (white) at the given fields, its packed map replaced."""
    def draw(renderer, kind, array):
        from bumpkit.mesh.material_layers import MaterialLayers

        white = TextureRef(image=np.ones((2, 2, 4), np.float32), source="test", srgb=False)
        material = MaterialDesc(name="layered", lighting="pbr", base_color=(0.1, 0.1, 0.1, 1.0), roughness=0.6,
                                layers=MaterialLayers(clearcoat=1.0, clearcoat_roughness=0.3, ior=1.8),
                                **{name: white for name in textures})
        maps = replace(material_maps(material), **{kind.field: array})
        scene = Scene(mesh=quad(), maps=maps, light_eye=(0.0, 0.0, 1.0))
        return np.asarray(renderer.render(scene, material_technique(material), 0.0, material_params(material)))
    return draw


DRAWS = {
    "layer": _layered(clearcoat_texture=True),
    "layer_color": _layered(specular_color_texture=True),
    "specular": _classic("specular-map", kshi=8.0),
    "gloss": _classic("gloss-map"),
    "decal": _classic("decal"),
    "metallic_roughness": _gltf,
    "occlusion": _gltf,
    "emission": _gltf,
}


def test_every_kind_with_a_stand_in_has_a_drawing_here():
    assert set(DRAWS) == {k.name for k in STANDING_IN}


@pytest.mark.parametrize("kind", STANDING_IN, ids=lambda k: k.name)
def test_a_stand_in_draws_as_a_map_of_its_texel_and_another_texel_draws_otherwise(renderer, kind):
    draw = DRAWS[kind.name]
    renderer.resize((64, 64))
    texel = kind.stand_in_array()
    layers = texel.shape[:1] if kind.layers else ()  # a 2D array: each layer its own texel
    same = np.broadcast_to(texel, layers + (8, 8) + texel.shape[2 + len(layers):]).copy()
    missing, given = draw(renderer, kind, None), draw(renderer, kind, same)
    np.testing.assert_array_equal(missing, given, err_msg=f"{kind.name}: the stand-in changes the picture")
    other = _sample_array(kind, np.random.default_rng(7))
    other[...] = other.flat[3] if kind.stand_in_dtype == "uint8" else np.float32(0.25)
    if kind.name == "decal":
        other[..., 3] = 1.0  # an opaque decal shows
    assert np.abs(draw(renderer, kind, other).astype(int) - missing).max() > 8, \
        f"{kind.name}: the drawing does not read the map (the check could not fail)"


SHEEN_CHUNK = """\
// A throwaway technique's chunk: the picture tinted by a map of a kind added for the test.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

vec4 apply_sheen(Surface s, ShadingFrame f, vec4 shaded)
{
    return vec4(shaded.rgb * texture(sheen_map, s.uv).rgb, shaded.a);
}
#define STAGE_OUTPUT apply_sheen
"""


def test_a_new_map_kind_is_its_record_its_chunk_and_their_entries(renderer, monkeypatch):
    """The walk-through of docs: adding a technique with a new map kind. What the edit of
    each file would make at import (the record in bumpkit.map_kinds and the unit table it
    derives, the chunk's text and declaration, the technique) is set here, and nothing
    else: the sampler's declaration, its unit binding, the map set's array and its
    stand-in follow from the record."""
    from bumpkit import map_kinds
    from bumpkit.gl import shader_source, textures
    from bumpkit.techniques import chunks
    from bumpkit.techniques.model import Technique

    sheen = MapKind("sheen", "sheen_map", 14, "a throwaway tint", stand_in=(1.0, 1.0, 1.0, 1.0))
    monkeypatch.setitem(map_kinds.MAP_KINDS, "sheen", sheen)            # file 1: the map kind
    monkeypatch.setitem(map_kinds.BY_SAMPLER, "sheen_map", sheen)
    monkeypatch.setattr(map_kinds, "MATERIAL_KINDS", (*MATERIAL_KINDS, sheen))
    monkeypatch.setitem(textures.SAMPLER_UNITS, "sheen_map", 14)
    monkeypatch.setitem(shader_source._TEXTS, "chunks/sheen.frag.glsl", SHEEN_CHUNK)  # file 2: the chunk
    technique = Technique(name="sheen", title="Sheen", section="test", summary="a tint by a sheen map",  # file 3
                          chunks=(chunks.ALBEDO, chunks.Chunk("chunks/sheen.frag.glsl", "STAGE_OUTPUT", ("sheen_map",))))
    renderer.resize((64, 64))
    tint = np.broadcast_to(np.float32([1.0, 0.5, 0.25, 1.0]), (8, 8, 4)).copy()
    plain = Scene(mesh=quad(), maps=constant_maps(ALBEDO, 0.0), light_eye=(0.5, 0.4, 1.0))
    tinted = replace(plain, maps=constant_maps(ALBEDO, 0.0, extra={"sheen": tint}))
    without, with_map = (np.asarray(renderer.render(s, technique, 0.0)).astype(int) for s in (plain, tinted))
    phong = np.asarray(renderer.render(plain, "phong", 0.0)).astype(int)
    np.testing.assert_array_equal(without, phong)  # the stand-in (white) leaves the picture as it is
    lit = without[..., 3] == 255
    assert lit.sum() > 100
    for channel, factor in enumerate((1.0, 0.5, 0.25)):  # the map's texels reach the picture
        assert np.abs(with_map[lit][:, channel] - np.round(without[lit][:, channel] * factor)).max() <= 1
