"""Every texture slot the glTF importer reads and every MTL map statement the OBJ importer
loads is a map kind's (bumpkit.map_kinds.MAP_KINDS ``gltf``/``mtl``), and each kind's slot
fills that kind's SurfaceMaps field with the file's samples."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.map_kinds import MAP_KINDS, MATERIAL_KINDS
from bumpkit.mesh import gltf, load_model, mtl
from bumpkit.scenes.model_scene import material_maps
from tests.mesh.gltf_builder import QUAD_INDICES, QUAD_NORMALS, QUAD_POSITIONS, QUAD_UVS, GltfBuilder
from tests.mesh.test_obj import QUAD, png, write

GLTF_SLOTS = {slot for kind in MAP_KINDS.values() for slot in kind.gltf}
MTL_STATEMENTS = {statement for kind in MAP_KINDS.values() for statement in kind.mtl}


def _spy(monkeypatch, module, owner, name, position):
    """The slot or statement names a loader method is asked for (argument ``position``)."""
    asked = []
    original = getattr(owner, name)

    def spy(*args, **kwargs):
        asked.append(args[position])
        return original(*args, **kwargs)

    monkeypatch.setattr(owner, name, spy)
    return asked


def _sample(i: int) -> int:
    return 17 * (i + 1)  # a different 8-bit sample for each slot


def test_every_gltf_slot_read_is_a_kinds_and_fills_its_field(tmp_path, monkeypatch):
    """An ``EXTENSION/slot`` is a texture of the material's extension; the layers' kinds
    pack their textures' channels into the layers their records declare (bumpkit.scenes.layer_maps),
    every one of them."""
    from bumpkit.map_kinds import CHANNELS
    from bumpkit.maps.color_space import srgb_decode
    from bumpkit.scenes.layer_maps import PACKED_KINDS

    asked = _spy(monkeypatch, gltf, gltf._GltfLoader, "_texture", 3)
    b = GltfBuilder()
    textures = {slot: b.texture(b.png_image(np.full((2, 2, 4), _sample(i), np.uint8)))
                for i, slot in enumerate(sorted(GLTF_SLOTS))}
    pbr = {s: {"index": textures[s]} for s in ("baseColorTexture", "metallicRoughnessTexture")}
    rest = {s: {"index": t} for s, t in textures.items() if s not in pbr and "/" not in s}
    extensions: dict = {}
    for s, t in textures.items():
        if "/" in s:
            name, texture = s.split("/")
            extensions.setdefault(name, {})[texture] = {"index": t}
    material = b.material(name="m", pbrMetallicRoughness=pbr, emissiveFactor=[1, 1, 1], extensions=extensions, **rest)
    b.json["extensionsUsed"] = sorted(extensions)
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS},
                       indices=QUAD_INDICES, material=material))
    model = load_model(b.write_glb(tmp_path / "m.glb"))
    assert set(asked) == GLTF_SLOTS, "a slot the importer reads is no map kind's, or a kind's slot is not read"
    maps = material_maps(model.material_of(0))
    for i, slot in enumerate(sorted(GLTF_SLOTS)):
        (kind,) = [k for k in MATERIAL_KINDS if slot in k.gltf]
        array = getattr(maps, kind.field)
        assert array is not None, f"{slot}: kind {kind.name} got no map"
        if kind.name in PACKED_KINDS:
            field = kind.material_fields[kind.gltf.index(slot)]
            (index, read, into), = [(n, r, t) for n, layer in enumerate(kind.layers) for f, r, t in layer.sources
                                    if f == field]
            for channel, target in zip(read, into):
                value = _sample(i) / 255.0
                want = srgb_decode(np.float32(value)) if kind.is_colour(field) and channel != "a" else value
                assert array[index, 0, 0, CHANNELS.index(target)] == pytest.approx(want, abs=1e-6), slot
            continue
        sample = float(np.asarray(array, np.float32)[0, 0, 0]) * (255.0 if array.dtype != np.uint8 else 1.0)
        if kind.name != "emission":  # the emission map carries its factor; a normal map is stored 0.5 n + 0.5
            assert round(sample) == _sample(i), slot


KIND_OF_STATEMENT = {"map_kd": "color", "map_d": "color", "map_ks": "specular", "map_ns": "gloss", "disp": "height",
                     "bump": "height", "norm": "normal", "map_ke": "emission"}


def test_every_mtl_statement_loaded_is_a_kinds_and_fills_its_field(tmp_path, monkeypatch):
    asked = _spy(monkeypatch, mtl, mtl, "_load_texture", 2)
    assert set(KIND_OF_STATEMENT) == MTL_STATEMENTS
    lines = ["newmtl m", "Ke 1 1 1"]
    for i, statement in enumerate(sorted(mtl._MAP_KEYS)):
        png(tmp_path, f"{statement}.png", np.full((2, 2, 4), 20 * (i + 1), np.uint8))
        lines.append(f"{statement} {statement}.png")
    write(tmp_path, "m.mtl", "\n".join(lines) + "\n")
    model = load_model(write(tmp_path, "m.obj", "mtllib m.mtl\n" + QUAD + "usemtl m\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"))
    loaded = set(asked)
    assert loaded <= MTL_STATEMENTS, f"loaded but no map kind's: {sorted(loaded - MTL_STATEMENTS)}"
    assert MTL_STATEMENTS <= loaded | {"bump"}, f"a kind's statement is not loaded: {sorted(MTL_STATEMENTS - loaded)}"
    material = model.material_of(0)
    maps = material_maps(material)
    for statement in sorted(MTL_STATEMENTS - {"bump", "map_d"}):  # bump: disp wins the heights; map_d: colour's alpha
        kind = MAP_KINDS[KIND_OF_STATEMENT[statement]]
        assert statement in kind.mtl
        assert any(getattr(material, f) is not None for f in kind.material_fields), f"{statement}: {kind.name}"
        if kind.name != "emission":  # an MTL material is lit by the lecture's core, which draws no emission
            assert getattr(maps, kind.field) is not None, f"{statement}: kind {kind.name} got no map"


@pytest.mark.parametrize("statement,kind", [("bump", "height"), ("map_d", "color")])
def test_a_bump_map_alone_is_the_heights_and_map_d_the_colours_alpha(tmp_path, statement, kind):
    png(tmp_path, "a.png", np.full((2, 2, 4), 100, np.uint8))
    write(tmp_path, "m.mtl", f"newmtl m\n{statement} a.png\n")
    model = load_model(write(tmp_path, "m.obj", "mtllib m.mtl\n" + QUAD + "usemtl m\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"))
    maps = material_maps(model.material_of(0))
    array = getattr(maps, MAP_KINDS[kind].field)
    value = float(array[0, 0] if array.ndim == 2 else array[0, 0, 3])
    assert round(value if array.dtype == np.uint8 else value * 255.0) == 100
